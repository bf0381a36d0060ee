//! The intruders' radical Voronoi solid fraction φ_I = V_I / V_cell
//! ([`crate::lift::intruder_cell`]), averaged over the intruders, at every 4th point-probe
//! sample (a cell costs about as much as a probe sample, and φ_I changes on the probe's time
//! scale or slower); written as `phi_i.csv` from the checkpointed series.

use super::RunObserver;
use crate::app::run::{RunError, Runner};
use crate::sim::schedule::{Cadence, Needs};
use std::time::Instant;

pub(super) struct IntruderCell;

impl RunObserver for IntruderCell {
    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        let (every, from) = r.pcfg.point?;
        (!r.sim.tethers.is_empty()).then(|| {
            (
                Cadence::Every {
                    every: 4 * every,
                    from,
                },
                Needs::STATE,
            )
        })
    }

    fn run(r: &mut Runner) -> Result<(), RunError> {
        let t0 = Instant::now();
        let sim = &r.sim;
        let (sites, b) = crate::lift::intruder_cell::sites(&sim.state, &sim.model);
        let each: Vec<f64> = sim
            .tethers
            .iter()
            .map(|t| {
                let slot = sim.state.slot_of_id[t.id as usize] as usize;
                crate::lift::intruder_cell::phi_i(&sites, &b, slot)
            })
            .collect();
        let mean = each.iter().sum::<f64>() / each.len() as f64;
        r.obs.phi_i.push([sim.time(), mean]);
        r.sim.timers.add("probes", t0.elapsed());
        Ok(())
    }
}
