//! The signals that stop a run with a checkpoint: SIGINT (Ctrl-C), SIGTERM (`kill`, `scancel`,
//! a pre-empting scheduler) and SIGUSR1 (SLURM's early warning before a time limit,
//! `--signal=B:USR1@S`, forwarded by the batch script).
//!
//! The first of them sets a flag that the step loop reads before each step; the run then
//! writes its checkpoint and returns [`crate::app::run::RunError::Interrupted`] naming the
//! signal. A second one while that checkpoint is being written exits the process at once with
//! [`EXIT_SECOND_SIGNAL`] (the checkpoint is written atomically, so the previous one survives
//! intact): "Ctrl-C twice" is how a user says "now".

use signal_hook::SigId;
use signal_hook::consts::{SIGINT, SIGTERM, SIGUSR1};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Exit status of the process when a second signal arrives before the first was handled
/// (128 + SIGINT, the shell's status for a process ended by Ctrl-C).
pub const EXIT_SECOND_SIGNAL: i32 = 130;

/// The signals handled, in the order they are registered.
pub const SIGNALS: [i32; 3] = [SIGINT, SIGTERM, SIGUSR1];

/// The handlers of one run; dropping it unregisters them (so a process that runs several cases
/// one after another, as a SLURM task does, keeps one set).
pub struct Interrupts {
    /// Set by the first signal; arms the immediate exit on the next one.
    armed: Arc<AtomicBool>,
    /// The number of the last signal received, 0 while none.
    which: Arc<AtomicUsize>,
    ids: Vec<SigId>,
}

impl Interrupts {
    /// Install the handlers. Registration order matters: the conditional exit must run before
    /// the handler that arms it, so the first signal only arms.
    pub fn install() -> Interrupts {
        let armed = Arc::new(AtomicBool::new(false));
        let which = Arc::new(AtomicUsize::new(0));
        let mut ids = vec![];
        for sig in SIGNALS {
            for id in [
                signal_hook::flag::register_conditional_shutdown(
                    sig,
                    EXIT_SECOND_SIGNAL,
                    Arc::clone(&armed),
                ),
                signal_hook::flag::register(sig, Arc::clone(&armed)),
                signal_hook::flag::register_usize(sig, Arc::clone(&which), sig as usize),
            ]
            .into_iter()
            .flatten()
            {
                ids.push(id);
            }
        }
        Interrupts { armed, which, ids }
    }

    /// The signal that asked the run to stop, if any.
    pub fn received(&self) -> Option<i32> {
        if !self.armed.load(Ordering::Relaxed) {
            return None;
        }
        match self.which.load(Ordering::Relaxed) {
            0 => None,
            s => Some(s as i32),
        }
    }
}

impl Drop for Interrupts {
    fn drop(&mut self) {
        for id in self.ids.drain(..) {
            signal_hook::low_level::unregister(id);
        }
    }
}

/// The conventional name of a handled signal ("SIGUSR1"), for messages.
pub fn name(sig: i32) -> &'static str {
    signal_hook::low_level::signal_name(sig).unwrap_or("a signal")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_is_received_before_a_signal() {
        let i = Interrupts::install();
        assert_eq!(i.received(), None);
    }

    #[test]
    fn signal_names_are_the_conventional_ones() {
        assert_eq!(name(SIGUSR1), "SIGUSR1");
        assert_eq!(name(SIGTERM), "SIGTERM");
    }
}
