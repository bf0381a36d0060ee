//! What a batch task does after its run stopped on a signal: the exit status that the batch
//! script turns into `scontrol requeue $SLURM_JOB_ID` (same job id, so `afterok` chains stay
//! intact), or an error.
//!
//! Policy:
//! - SIGUSR1 is SLURM's early warning before the time limit (`--signal=B:USR1@S`, forwarded
//!   by the batch script; `scancel --batch --signal=USR1` sends it on demand): the checkpoint
//!   is written, and the task asks to be requeued ([`EXIT_REQUEUE`]) unless it has been
//!   requeued [`crate::app::sweep::slurm_site::MAX_REQUEUES`] times already (`SLURM_RESTART_COUNT`)
//!   or this allocation made no progress (the checkpoint is at the step the allocation began
//!   with: a time limit too short to reach the next step would requeue for ever).
//! - SIGTERM is `scancel`, a node going down, or pre-emption (SLURM requeues a pre-empted job
//!   itself when the partition says `PreemptMode=REQUEUE`): the checkpoint is written and the
//!   task ends with [`EXIT_TERMINATED`], without requeueing itself: a user's `scancel` means
//!   stop. The next `granlift sweep --slurm` resubmits it and it resumes from the checkpoint.
//! - SIGINT (a user at a terminal) likewise, with the shell's 130.

use signal_hook::consts::{SIGINT, SIGTERM, SIGUSR1};

/// "Checkpointed after the early warning: requeue me" (EX_TEMPFAIL of sysexits.h).
pub const EXIT_REQUEUE: u8 = 75;
/// Checkpointed after SIGTERM, not to be requeued (128 + SIGTERM).
pub const EXIT_TERMINATED: u8 = 143;
/// Checkpointed after SIGINT (128 + SIGINT).
pub const EXIT_INTERRUPTED: u8 = 130;

/// The exit status and the message of a task stopped by `signal` with its checkpoint at
/// `step`, having begun this allocation at `first_step`, after `restarts` requeues.
pub fn after_signal(
    signal: Option<i32>,
    first_step: u64,
    step: u64,
    restarts: u32,
    max_requeues: u32,
) -> (u8, String) {
    let at = format!("checkpoint at step {step}");
    match signal {
        Some(SIGUSR1) if step <= first_step => (
            1,
            format!(
                "error: the time-limit warning came before this allocation made any progress (it began at step {first_step}); not requeueing. Give the tasks a longer --time or a shorter --signal-lead"
            ),
        ),
        Some(SIGUSR1) if restarts >= max_requeues => (
            1,
            format!(
                "error: SIGUSR1 after {restarts} requeues ({at}); the cap is {max_requeues}: not requeueing. Resubmit with a longer --time, or raise --max-requeues"
            ),
        ),
        Some(SIGUSR1) => (
            EXIT_REQUEUE,
            format!(
                "SIGUSR1: {at}; requeue {} of at most {max_requeues}",
                restarts + 1
            ),
        ),
        Some(SIGTERM) => (
            EXIT_TERMINATED,
            format!("SIGTERM: {at}; not requeued (resubmit to continue)"),
        ),
        Some(SIGINT) | None => (EXIT_INTERRUPTED, format!("interrupted: {at}")),
        Some(s) => (
            EXIT_INTERRUPTED,
            format!("{}: {at}", crate::app::interrupt::name(s)),
        ),
    }
}

/// `SLURM_RESTART_COUNT`: how often SLURM requeued this job (0 outside SLURM).
pub fn restart_count() -> u32 {
    std::env::var("SLURM_RESTART_COUNT")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_early_warning_requeues_within_the_cap() {
        assert_eq!(after_signal(Some(SIGUSR1), 100, 500, 0, 20).0, EXIT_REQUEUE);
        assert_eq!(
            after_signal(Some(SIGUSR1), 100, 500, 19, 20).0,
            EXIT_REQUEUE
        );
        let (code, msg) = after_signal(Some(SIGUSR1), 100, 500, 20, 20);
        assert_eq!(code, 1);
        assert!(msg.contains("the cap is 20"), "{msg}");
    }

    #[test]
    fn an_allocation_without_progress_is_an_error() {
        let (code, msg) = after_signal(Some(SIGUSR1), 500, 500, 0, 20);
        assert_eq!(code, 1);
        assert!(msg.contains("longer --time"), "{msg}");
    }

    #[test]
    fn term_and_int_checkpoint_without_requeue() {
        assert_eq!(after_signal(Some(SIGTERM), 0, 5, 0, 20).0, EXIT_TERMINATED);
        assert_eq!(after_signal(Some(SIGINT), 0, 5, 0, 20).0, EXIT_INTERRUPTED);
        assert_eq!(after_signal(None, 0, 5, 0, 20).0, EXIT_INTERRUPTED);
    }
}
