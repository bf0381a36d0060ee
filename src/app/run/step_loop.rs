//! The step loop: "the runner only runs". One step at a time to the end of the run, each as
//! its plan says ([`crate::sim::schedule::ObserverSchedule::plan`], from the observers'
//! declarations in [`super::observers`]: fused or synchronous, which observers run); the
//! watchdog, the signals
//! (a checkpoint, then [`RunError::Interrupted`]), the adaptive stop (`time.until_se`), the
//! wall-clock checkpoints and the progress bar. What a step's end observes is in
//! [`super::observers`].

use super::observers::Observer;
use super::{RunError, Runner, UNTIL_SE_STOP, io};
use crate::output::atomic::write_atomic;
use crate::output::progress::Progress;
use crate::output::summary::Summary;
use crate::systems::watchdog;
use std::time::Instant;

/// The end-of-run line's list rebuilds: those of this run (a run started `--from` or
/// resumed carries the earlier ones in its total, which `summary.json` reports).
fn rebuild_line(session: u64, steps: u64, total: u64) -> String {
    let every = if session > 0 {
        format!(", one every {:.0} steps", steps as f64 / session as f64)
    } else {
        String::new()
    };
    if total > session {
        format!("{session} list rebuilds in this run{every} ({total} since t = 0)")
    } else {
        format!("{session} list rebuilds{every}")
    }
}

impl Runner<'_> {
    pub(super) fn drive(&mut self) -> Result<Summary, RunError> {
        let total = self.sim.model.total_steps;
        let first = self.sim.state.step;
        let t_end = total as f64 * self.sim.model.dt;
        let mut progress = Progress::new(self.opts.quiet, first, total);
        let sc = self.scene.clone();
        let start = Instant::now();
        let mut last_ck = Instant::now();
        let mut session_steps = 0u64;
        let session_rebuilds_from = self.sim.lists.rebuilds;
        // the adaptive stop (`time.until_se`), checked at fixed step multiples only
        let stop = self.stop.clone();
        // every observer's cadence, declared once: the plan of each step derives from it
        let observers = self.declare();
        let mut stopped_at: Option<u64> = None;
        if !self.opts.resume {
            // a last good state exists from the start
            self.checkpoint(0.0)?;
        }
        while self.sim.state.step < total {
            let next = self.sim.state.step + 1;
            // decided before the step, so that a step whose end is observed is not fused
            let interrupted = self.interrupt.received().is_some()
                || self
                    .opts
                    .stop_after_steps
                    .is_some_and(|n| session_steps + 1 >= n);
            let ck_due =
                interrupted || last_ck.elapsed().as_secs_f64() >= sc.output.checkpoint_wall_s;
            let plan = observers.plan(next, ck_due);
            if plan.fused {
                self.sim.step_fused(plan.diagnostics);
            } else {
                self.sim.step(plan.diagnostics);
            }
            session_steps += 1;
            let t_obs = Instant::now();
            if plan.runs(Observer::Watchdog)
                && let Err(d) =
                    watchdog::check(&sc, &self.sim.model, &self.sim.state, &self.sim.forces)
            {
                progress.finish();
                let msg = format!("{d}");
                let _ = write_atomic(&self.opts.out.join("diagnosis.txt"), msg.as_bytes());
                let _ = self.streams.lengths();
                return Err(RunError::Watchdog(
                    d,
                    self.opts.out.join("checkpoint.bin").display().to_string(),
                ));
            }
            self.observe(&plan)?;
            self.sim.timers.add("output", t_obs.elapsed());
            if next.is_multiple_of(200) {
                progress.update(next, self.sim.time(), t_end, "");
            }
            // before the checkpoint of an interruption, so that a run interrupted at a check
            // step that reaches the target stops there on resume as well
            if let Some(rule) = &stop
                && plan.runs(Observer::AdaptiveStop)
                && next < total
            {
                self.streams.lengths().map_err(io("flushing the outputs"))?;
                if rule
                    .reached(&self.opts.out, &self.scene)
                    .map_err(RunError::Io)?
                {
                    if !self.opts.quiet {
                        eprintln!(
                            "until_se: the lift SE reached {} at step {next} (t = {:.4} s)",
                            rule.target_se,
                            self.sim.time()
                        );
                    }
                    stopped_at = Some(next);
                    break;
                }
            }
            if plan.runs(Observer::Checkpoint) {
                // checkpoints only from a watchdog-clean state
                if let Err(d) =
                    watchdog::check(&sc, &self.sim.model, &self.sim.state, &self.sim.forces)
                {
                    progress.finish();
                    return Err(RunError::Watchdog(
                        d,
                        self.opts.out.join("checkpoint.bin").display().to_string(),
                    ));
                }
                if let (true, false, Some(sig)) =
                    (interrupted, self.opts.quiet, self.interrupt.received())
                {
                    progress.finish();
                    eprintln!(
                        "{}: writing a checkpoint (the same signal again exits at once)",
                        crate::app::interrupt::name(sig)
                    );
                }
                let t0 = Instant::now();
                self.checkpoint(start.elapsed().as_secs_f64())?;
                self.sim.timers.add("output", t0.elapsed());
                last_ck = Instant::now();
                if interrupted {
                    progress.finish();
                    let summary = self.summary(start.elapsed().as_secs_f64(), session_steps);
                    let _ = write_atomic(
                        &self.opts.out.join("summary.json"),
                        serde_json::to_string_pretty(&summary)
                            .unwrap_or_default()
                            .as_bytes(),
                    );
                    return Err(RunError::Interrupted {
                        signal: self.interrupt.received(),
                        step: self.sim.state.step,
                        t: self.sim.time(),
                        dir: self.opts.out.display().to_string(),
                        scene: self.scene_path.display().to_string(),
                    });
                }
            }
        }
        progress.finish();
        let wall = start.elapsed().as_secs_f64();
        self.checkpoint(wall)?;
        let mut summary = self.summary(wall, session_steps);
        if let (Some(step), Some(rule)) = (stopped_at, &stop) {
            // the mark that this run is complete although it ended before `duration`
            // (crate::app::sweep::finished)
            summary.extra.insert(
                UNTIL_SE_STOP.into(),
                serde_json::json!({
                    "step": step,
                    "target_se": rule.target_se,
                    "min_t_over_tau": rule.min_t_over_tau,
                    "min_avg_s": rule.min_avg_s,
                }),
            );
        }
        write_atomic(
            &self.opts.out.join("summary.json"),
            serde_json::to_string_pretty(&summary)
                .unwrap_or_default()
                .as_bytes(),
        )
        .map_err(io("writing summary.json"))?;
        if !self.opts.quiet {
            eprintln!("{}", self.sim.timers.table(wall));
            eprintln!(
                "{} mobile particles, {} steps in {:.2} s: {:.3e} particle-steps/s on {} thread(s); {}",
                self.sim.state.n(),
                session_steps,
                wall,
                summary.particle_steps_per_s,
                summary.threads,
                rebuild_line(
                    self.sim.lists.rebuilds - session_rebuilds_from,
                    session_steps,
                    self.sim.lists.rebuilds
                )
            );
        }
        Ok(summary)
    }
}

#[cfg(test)]
mod tests {
    use super::rebuild_line;

    /// A run from a developed flow reports its own rebuilds, not the flow's total.
    #[test]
    fn the_end_line_counts_this_runs_rebuilds() {
        assert_eq!(
            rebuild_line(33, 1995, 61400),
            "33 list rebuilds in this run, one every 60 steps (61400 since t = 0)"
        );
        assert_eq!(
            rebuild_line(40, 4000, 40),
            "40 list rebuilds, one every 100 steps"
        );
        assert_eq!(rebuild_line(0, 10, 0), "0 list rebuilds");
    }
}
