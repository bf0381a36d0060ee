//! A checkpoint requested at run time: every `output.checkpoint_wall_s` of wall clock and at
//! a signal (then the run ends, resumable). The step loop writes it
//! ([`crate::app::run`]'s `checkpoint.rs`), from a watchdog-clean state only.

use super::RunObserver;
use crate::app::run::Runner;
use crate::sim::schedule::{Cadence, Needs};

pub(super) struct Checkpoint;

impl RunObserver for Checkpoint {
    fn declare(_r: &Runner) -> Option<(Cadence, Needs)> {
        Some((Cadence::OnRequest, Needs::STATE))
    }
}
