//! The watchdog (`watchdog.every`): overlap and finiteness checks of the state and of its
//! force evaluation ([`crate::systems::watchdog::check`]). The step loop runs it, since a
//! failure ends the run (with `diagnosis.txt` and the last good checkpoint kept).

use super::RunObserver;
use crate::app::run::Runner;
use crate::sim::schedule::{Cadence, Needs};

pub(super) struct Watchdog;

impl RunObserver for Watchdog {
    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        Some((
            Cadence::every(r.scene.watchdog.every),
            Needs::STATE_AND_CONTACTS,
        ))
    }
}
