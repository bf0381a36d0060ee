//! The settled height and bulk solid fraction, once, at the end of settling
//! (`settle_steps`), from an instantaneous slab profile; reported in `summary.json`.

use super::RunObserver;
use crate::app::run::profiles::instant_profile;
use crate::app::run::{RunError, Runner, base_floor};
use crate::probe::slab::surface_and_bulk;
use crate::sim::schedule::{Cadence, Needs};

pub(super) struct Settled;

impl RunObserver for Settled {
    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        let k = r.sim.model.settle_steps;
        (k > 0).then_some((Cadence::At(k), Needs::STATE))
    }

    fn run(r: &mut Runner) -> Result<(), RunError> {
        let rows = instant_profile(&r.sim, r.floor, r.bin);
        r.obs.settled = surface_and_bulk(&rows, base_floor(&r.scene, &r.sim), r.sim.model.d_ref);
        Ok(())
    }
}
