//! The command-line options of `granlift sweep` for SLURM and for the entries its batch
//! scripts call (clap, flattened into [`crate::app::cli::Command::Sweep`]).

use crate::app::sweep::slurm_site::Site;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone, Default)]
pub struct SlurmArgs {
    /// Submit the sweep as SLURM jobs (sbatch) instead of running it here; run it again to
    /// submit only what is missing. See docs/cluster.md.
    #[arg(long)]
    pub slurm: bool,
    /// With --slurm: print the batch scripts and the sbatch lines; submit nothing.
    #[arg(long, requires = "slurm")]
    pub dry_run: bool,
    /// Print where each task stands (done, running, pending, failed, never run) from the done
    /// markers and, when SLURM is there, squeue. SWEEP may be the sweep's output folder.
    #[arg(long, conflicts_with_all = ["slurm", "plan"])]
    pub status: bool,
    /// SLURM partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// SLURM account.
    #[arg(long)]
    pub account: Option<String>,
    /// SLURM quality of service.
    #[arg(long)]
    pub qos: Option<String>,
    /// SLURM node constraint (features).
    #[arg(long)]
    pub constraint: Option<String>,
    /// Any other sbatch option, repeatable: --sbatch-arg=--exclusive.
    #[arg(long = "sbatch-arg", allow_hyphen_values = true)]
    pub sbatch_arg: Vec<String>,
    /// A file of shell lines run before granlift in every batch script (module load ...).
    #[arg(long)]
    pub preamble: Option<PathBuf>,
    /// Time limit per task, HH:MM:SS or D-HH:MM:SS (default: from the estimate, with margin).
    #[arg(long)]
    pub time: Option<String>,
    /// Memory per task as sbatch takes it, e.g. 2G (default: from the estimate, with margin).
    #[arg(long)]
    pub mem: Option<String>,
    /// Array tasks running at once (default: no limit).
    #[arg(long)]
    pub max_running: Option<usize>,
    /// Intruder cases per array task (default 1), for partitions that allocate whole nodes.
    #[arg(long)]
    pub cases_per_task: Option<usize>,
    /// Seconds before the time limit at which SLURM sends SIGUSR1 (default 180).
    #[arg(long)]
    pub signal_lead: Option<u32>,
    /// Requeues per task after the time-limit warning before it stops with an error (default 20).
    #[arg(long)]
    pub max_requeues: Option<u32>,
    /// Run one task of the sweep (KIND:INDEX[,INDEX...]); what each batch task calls.
    #[arg(long, hide = true)]
    pub run_task: Option<String>,
    /// Write sweep.csv, the figures and missing.txt from the cases that have finished, and
    /// run nothing (a partial sweep, one still running elsewhere; SLURM's collect job).
    #[arg(long)]
    pub collect: bool,
}

impl SlurmArgs {
    /// The site options given on the command line.
    pub fn site(&self) -> Result<Site, String> {
        let preamble = match &self.preamble {
            Some(p) => Some(
                std::fs::read_to_string(p)
                    .map_err(|e| format!("cannot read --preamble {}: {e}", p.display()))?,
            ),
            None => None,
        };
        Ok(Site {
            partition: self.partition.clone(),
            account: self.account.clone(),
            qos: self.qos.clone(),
            constraint: self.constraint.clone(),
            sbatch_args: self.sbatch_arg.clone(),
            preamble,
            time: self.time.clone(),
            mem: self.mem.clone(),
            max_running: self.max_running,
            cases_per_task: self.cases_per_task,
            signal_lead_s: self.signal_lead,
            max_requeues: self.max_requeues,
        })
    }
}
