//! The last step of the run: the step loop ends there and writes the final checkpoint and
//! `summary.json`. Declared so that the last step is never fused.

use super::RunObserver;
use crate::app::run::Runner;
use crate::sim::schedule::{Cadence, Needs};

pub(super) struct End;

impl RunObserver for End {
    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        Some((Cadence::At(r.sim.model.total_steps), Needs::STATE))
    }
}
