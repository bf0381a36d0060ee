//! `granlift sweep SWEEP --out DIR --slurm`: a sweep as a set of SLURM jobs, with the same
//! results bit for bit as the local sweep (every batch task runs
//! [`crate::app::sweep_task`], the local sweep's own execution path).
//!
//! One concept per file: the site options (`crate::app::sweep::slurm_site`, part of the sweep file), its command-line flags (`crate::app::slurm_args`), which jobs to submit ([`jobs`]), their
//! batch scripts ([`script`]), the record of accepted job ids ([`ledger`]), submitting them
//! ([`submit`]), the queue as `squeue -r` shows it ([`queue`]), the per-task status from the
//! done markers and the queue ([`status`]), and what a task does after a signal
//! ([`requeue`]). The user's guide is `docs/cluster.md`.

pub mod command;
pub mod jobs;
pub mod ledger;
pub mod queue;
pub mod requeue;
pub mod script;
pub mod status;
pub mod submit;

use std::path::{Path, PathBuf};

/// Find a program on `PATH`.
pub fn which(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(program))
        .find(|p| is_executable(p))
}

fn is_executable(p: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(p).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}
