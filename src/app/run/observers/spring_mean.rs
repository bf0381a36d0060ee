//! The mean spring force over the averaging window, Σ F_s,y / n from the profiles' start,
//! every step (a lattice contributes the mean over its intruders per step); carried by the
//! checkpoint, reported in `summary.json`.

use super::RunObserver;
use crate::app::run::{RunError, Runner};
use crate::sim::schedule::{Cadence, Needs};

pub(super) struct SpringMean;

impl RunObserver for SpringMean {
    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        (!r.sim.tethers.is_empty()).then_some((
            Cadence::Every {
                every: 1,
                from: r.profile_start,
            },
            Needs::STEP_RESULTS,
        ))
    }

    fn run(r: &mut Runner) -> Result<(), RunError> {
        if r.obs.spring_n == 0 {
            r.obs.spring_t[0] = r.sim.time();
        }
        r.obs.spring_sum += if r.sim.tethers.len() == 1 {
            r.sim.spring_force
        } else {
            // a lattice: the mean over its intruders
            let e = &r.sim.tether_each;
            e.iter().map(|p| p.0).sum::<f64>() / e.len().max(1) as f64
        };
        r.obs.spring_n += 1;
        r.obs.spring_t[1] = r.sim.time();
        Ok(())
    }
}
