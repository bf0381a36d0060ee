//! The adaptive stop (`time.until_se`, [`crate::app::adaptive_stop::StopRule`]): the lift SE
//! against its target at fixed step multiples only, so that a resumed or requeued case stops
//! at the step an uninterrupted one does. The step loop runs it, since it may end the run.

use super::RunObserver;
use crate::app::run::Runner;
use crate::sim::schedule::{Cadence, Needs};

pub(super) struct AdaptiveStop;

impl RunObserver for AdaptiveStop {
    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        Some((r.stop.as_ref()?.cadence(), Needs::STATE))
    }
}
