//! Why a command failed: the text to print on stderr and the exit status (2 for bad input such
//! as an invalid scene file, 1 for a failed run, 130 for a run interrupted with a checkpoint),
//! shared by every command (`commands.rs`, the SLURM commands) so that `main.rs` only prints it
//! and exits.

/// Why a command failed: what to print on stderr (already printed when `None`) and the exit
/// status.
#[derive(Debug)]
pub struct Failure {
    pub code: u8,
    pub message: Option<String>,
}

impl Failure {
    /// A failed command (exit status 1): `error: {what}`.
    pub fn error(what: impl std::fmt::Display) -> Failure {
        Failure {
            code: 1,
            message: Some(format!("error: {what}")),
        }
    }

    /// Bad input (exit status 2): `error: {what}`.
    pub fn input(what: impl std::fmt::Display) -> Failure {
        Failure {
            code: 2,
            ..Failure::error(what)
        }
    }
}
