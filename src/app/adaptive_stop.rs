//! The adaptive stop of an intruder run (`time.until_se`): the run ends at the first step
//! that is a multiple of `check_every` where the lift's standard error has reached the
//! target; `time.duration` is the cap.
//!
//! The SE is that of [`crate::stats::average`] over the spring forces F_s,y in
//! `tether.csv` over the window `granlift lift` would average over
//! ([`crate::lift::experiment::averaging_window`]: from the averaging start, or later where
//! MSER finds the flow or the spring not yet steady), over m_I g_y; T/τ and T are that
//! window's. So a case stops only when the average `lift` quotes has reached the target (a
//! flow still adapting to a large intruder moves the window's start and keeps the case
//! running). The files are read back as written (the same decimal digits an uninterrupted
//! run, a resumed one and `granlift lift` see), and checked only at fixed step multiples, so
//! a resumed or requeued case stops at exactly the step an uninterrupted one does.

use crate::lift::experiment::read_csv;
use crate::lift::models::volume;
use crate::scene::Scene;
use std::path::Path;

/// When and on what to stop.
#[derive(Debug, Clone, PartialEq)]
pub struct StopRule {
    pub target_se: f64,
    /// The least T/τ at which the run may stop.
    pub min_t_over_tau: f64,
    /// The least averaging time T [s] at which the run may stop.
    pub min_avg_s: f64,
    pub check_every: u64,
    /// The averaging start [s].
    pub start_s: f64,
    /// m_I g_y [N].
    pub weight: f64,
    /// The tether sample interval [s].
    pub dt_sample: f64,
}

impl StopRule {
    /// The rule of a scene (defaults filled in), if it has one.
    pub fn of(scene: &Scene) -> Option<StopRule> {
        let u = scene.time.until_se.as_ref()?;
        let intr = scene.intruder.as_ref()?;
        let g_y = crate::scene::resolve(scene).gravity.y.abs();
        Some(StopRule {
            target_se: u.se,
            min_t_over_tau: u.min_t_over_tau,
            min_avg_s: u.min_avg_s,
            check_every: u.check_every,
            start_s: scene
                .output
                .profiles
                .start
                .unwrap_or(0.5 * scene.time.duration),
            weight: intr.density * volume(intr.diameter) * g_y,
            dt_sample: scene.time.dt * scene.output.tether_every as f64,
        })
    }

    /// The check steps: every `check_every` steps from t = 0, never step 0 (what the
    /// runner declares for its adaptive-stop observer).
    pub fn cadence(&self) -> crate::sim::schedule::Cadence {
        crate::sim::schedule::Cadence::Every {
            every: self.check_every,
            from: 1,
        }
    }

    /// The lift SE over the tether series in `tether.csv` from the averaging start (not
    /// trimmed as `lift` trims it: [`StopRule::window_se`] is what the stop uses), the
    /// number of correlation times T/τ it spans and the averaging time T [s]; `None` while
    /// there are too few samples (under 32).
    pub fn lift_se(&self, tether_csv: &Path) -> Result<Option<(f64, f64, f64)>, String> {
        let (h, rows) = read_csv(tether_csv)?;
        let col = |n: &str| {
            h.iter()
                .position(|c| c == n)
                .ok_or_else(|| format!("{}: no column {n}", tether_csv.display()))
        };
        let (kt, kf) = (col("t_s")?, col("spring_force_n")?);
        let f: Vec<f64> = rows
            .iter()
            .filter(|r| r.get(kt).is_some_and(|t| *t >= self.start_s))
            .filter_map(|r| r.get(kf).copied())
            .collect();
        Ok(crate::stats::average(&f, self.dt_sample)
            .map(|a| (a.se / self.weight, a.t_over_tau, a.avg_s)))
    }

    /// May the run stop at an SE `se` over `t_over_tau` correlation times and `avg_s`
    /// seconds?
    pub fn satisfied(&self, se: f64, t_over_tau: f64, avg_s: f64) -> bool {
        se <= self.target_se && t_over_tau >= self.min_t_over_tau && avg_s >= self.min_avg_s
    }

    /// Has the target been reached, over the window `lift` chooses in the run folder `dir`
    /// (its `thermo.csv` and `tether.csv`)?
    pub fn reached(&self, dir: &Path, scene: &Scene) -> Result<bool, String> {
        Ok(self
            .window_se(dir, scene)?
            .is_some_and(|(se, n, t)| self.satisfied(se, n, t)))
    }

    /// The lift SE over the window `lift` chooses in the run folder `dir`, with its T/τ and
    /// averaging time T [s]; `None` under 32 samples in the window.
    pub fn window_se(&self, dir: &Path, scene: &Scene) -> Result<Option<(f64, f64, f64)>, String> {
        let w = crate::lift::experiment::averaging_window(dir, scene)?;
        let f: Vec<f64> =
            w.t.iter()
                .zip(&w.spring)
                .filter(|(t, _)| **t >= w.t0)
                .map(|(_, f)| *f)
                .collect();
        Ok(crate::stats::average(&f, self.dt_sample)
            .map(|a| (a.se / self.weight, a.t_over_tau, a.avg_s)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_fall_on_fixed_multiples() {
        let r = StopRule {
            target_se: 0.05,
            min_t_over_tau: 50.0,
            min_avg_s: 10.0,
            check_every: 1000,
            start_s: 0.0,
            weight: 1.0,
            dt_sample: 1e-4,
        };
        let due = |k| r.cadence().due(k, false);
        assert!(!due(0) && !due(999) && due(1000) && due(5000) && !due(5001));
    }

    #[test]
    fn the_target_counts_only_over_enough_correlation_times() {
        let r = StopRule {
            target_se: 0.05,
            min_t_over_tau: 50.0,
            min_avg_s: 10.0,
            check_every: 1000,
            start_s: 0.0,
            weight: 1.0,
            dt_sample: 1e-4,
        };
        assert!(r.satisfied(0.05, 50.0, 10.0) && r.satisfied(0.01, 400.0, 20.0));
        assert!(!r.satisfied(0.01, 49.9, 20.0), "too few correlation times");
        assert!(!r.satisfied(0.01, 400.0, 9.9), "too short an average");
        assert!(!r.satisfied(0.051, 400.0, 20.0), "SE above the target");
    }
}
