//! The coarse-graining probes (CG profiles, the point probe, the w study), each at its own
//! cadence from its own start ([`crate::app::probes`]), on steps whose force evaluation
//! recorded the contacts; then the CG block series.

use super::RunObserver;
use crate::app::run::{RunError, Runner};
use crate::sim::schedule::{Cadence, Needs};
use std::time::Instant;

pub(super) struct Probes;

impl RunObserver for Probes {
    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        Some((r.pcfg.cadence()?, Needs::STATE_AND_CONTACTS))
    }

    fn run(r: &mut Runner) -> Result<(), RunError> {
        let t0 = Instant::now();
        r.ensure_slab();
        r.obs
            .probes
            .observe(&r.pcfg, &r.scene, &r.sim, r.obs.slab.as_ref());
        r.cg_block();
        r.sim.timers.add("probes", t0.elapsed());
        Ok(())
    }
}
