//! A sample of the slab profiles (`profiles.csv`, written from the accumulator at every
//! checkpoint by [`crate::app::run::write_profiles`]) every `output.profiles.every` steps from
//! the profiles' start, and the block series of the bulk figures.

use super::RunObserver;
use crate::app::run::{RunError, Runner};
use crate::sim::schedule::{Cadence, Needs};

pub(super) struct SlabProfile;

impl RunObserver for SlabProfile {
    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        Some((
            Cadence::Every {
                every: r.scene.output.profiles.every,
                from: r.profile_start,
            },
            Needs::STATE,
        ))
    }

    fn run(r: &mut Runner) -> Result<(), RunError> {
        let gy = r.sim.model.gravity_at(r.sim.state.step).y;
        r.ensure_slab();
        let t = r.sim.time();
        if let Some(s) = r.obs.slab.as_mut() {
            s.sample(&r.sim.state, &r.sim.model, t, gy);
        }
        r.slab_block();
        Ok(())
    }
}
