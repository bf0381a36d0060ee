//! `granlift sweep SWEEP --plan`: every task of the sweep (developed flows, reference runs,
//! intruder cases) with its folder, its cost in particle-steps and core-hours, and where it
//! stands on disk, then the totals of what is left. The cost of a task is its mobile particles
//! × the steps it runs (a flow from t = 0, the others from the developed state); for a case
//! with an adaptive stop (`until_se`) that is the cap, an upper bound. Core-hours convert at
//! [`PLAN_RATE`] particle-steps/s per core (docs/performance.md).

use super::sweep::{PLAN_RATE, Plan, Task, finished};

/// Particle-steps a task runs in all.
pub fn task_particle_steps(plan: &Plan, t: &Task) -> f64 {
    let d = crate::scene::derived::derive(&t.scene);
    let from = if t.from.is_some() {
        (plan.sweep.develop / t.scene.time.dt).round()
    } else {
        0.0
    };
    d.mobile as f64 * (d.steps as f64 - from).max(0.0)
}

/// Fraction of a task that is done: 1 when finished, the summary's steps over the task's
/// steps when a run was interrupted, 0 when nothing ran.
/// `fin`: [`finished`] of the task.
fn done_fraction(plan: &Plan, t: &Task, fin: &Result<bool, String>) -> f64 {
    match fin {
        Ok(true) => return 1.0,
        // another scene's run, or a malformed summary: nothing of this task is done
        Err(_) => return 0.0,
        Ok(false) => {}
    }
    let Some(v) = std::fs::read_to_string(t.dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
    else {
        return 0.0;
    };
    let Some(done) = v["steps"].as_u64() else {
        return 0.0;
    };
    let total = (t.scene.time.duration / t.scene.time.dt).round();
    let from = if t.from.is_some() {
        (plan.sweep.develop / t.scene.time.dt).round()
    } else {
        0.0
    };
    ((done as f64 - from) / (total - from).max(1.0)).clamp(0.0, 1.0)
}

/// The plan as text: one line per task, then the totals.
pub fn plan_text(plan: &Plan) -> String {
    let hours = |ps: f64| ps / PLAN_RATE / 3600.0;
    let mut out = String::new();
    let (mut all, mut left) = (0.0, 0.0);
    let adaptive = plan.sweep.until_se.is_some();
    for (what, tasks) in [
        ("develop", &plan.flows),
        ("reference", &plan.refs),
        ("case", &plan.runs),
    ] {
        for t in tasks.iter() {
            let ps = task_particle_steps(plan, t);
            let fin = finished(&t.dir, &t.scene);
            let f = done_fraction(plan, t, &fin);
            all += ps;
            left += ps * (1.0 - f);
            let state = if let Err(e) = &fin {
                format!("cannot run here: {e}")
            } else if f >= 1.0 {
                "done".to_string()
            } else if f > 0.0 {
                format!("{:.0} % done", 100.0 * f)
            } else {
                "not started".to_string()
            };
            let cap = if adaptive && what == "case" {
                " (cap: until_se may stop it sooner)"
            } else {
                ""
            };
            out += &format!(
                "{what} {}  {ps:.2e} particle-steps, {:.2} core-hours{cap}; {state}\n",
                t.dir.display(),
                hours(ps)
            );
        }
    }
    out += &format!(
        "total {all:.2e} particle-steps ({:.1} core-hours), left {left:.2e} ({:.1} core-hours) at {PLAN_RATE:.1e} particle-steps/s per core\n",
        hours(all),
        hours(left)
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// Every task gets a line with its cost; a finished task counts as done and drops out
    /// of what is left.
    #[test]
    fn the_plan_lists_each_task_with_its_cost_and_state() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let out = std::env::temp_dir().join(format!("granlift-plan-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let plan = Plan::load(
            &root.join("scenes/tests/sweep_tiny.ron"),
            &out.join("sweep"),
            Some(&out.join("cache")),
            &[],
            false,
        )
        .unwrap();
        let text = plan_text(&plan);
        let lines: Vec<&str> = text.lines().collect();
        let n = plan.flows.len() + plan.refs.len() + plan.runs.len();
        assert_eq!(lines.len(), n + 1, "{text}");
        assert!(
            lines[..n].iter().all(|l| l.ends_with("not started")),
            "{text}"
        );
        let [f, r, c] = plan.particle_steps();
        assert!(
            lines[n].starts_with(&format!("total {:.2e}", f + r + c)),
            "{text}"
        );
        // the developed flow finished: its summary records all its steps
        let flow = &plan.flows[0];
        std::fs::create_dir_all(&flow.dir).unwrap();
        let steps = (flow.scene.time.duration / flow.scene.time.dt).round() as u64;
        std::fs::write(
            flow.dir.join("summary.json"),
            format!("{{\"steps\": {steps}}}"),
        )
        .unwrap();
        let text = plan_text(&plan);
        assert!(text.lines().next().unwrap().ends_with("; done"), "{text}");
        let left = f + r + c - task_particle_steps(&plan, flow);
        assert!(text.contains(&format!("left {left:.2e}")), "{text}");
        let _ = std::fs::remove_dir_all(out);
    }
}
