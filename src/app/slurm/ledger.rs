//! The ledger of a SLURM sweep, `DIR/slurm/ledger.json`: the sweep it belongs to and every job
//! sbatch accepted, written atomically after each accepted submission. A submission cut off
//! half-way (sbatch refused the 3rd job) leaves exactly the accepted jobs in it, so a rerun
//! sees them in the queue and submits nothing twice; a refused job is never recorded.

use crate::output::atomic::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One accepted job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// SLURM's job id (of the array, for an array job).
    pub job_id: String,
    /// The job's name in this sweep (`flow-0`, `cases-2`, `collect`).
    pub name: String,
    /// Submission round (1 for the first `--slurm`, 2 for the next, ...).
    pub round: u32,
    /// The batch script.
    pub script: PathBuf,
    /// Whether it is a job array; then `tasks[i]` is what array task `i` runs.
    pub array: bool,
    /// The sweep tasks (`case:3`) each array task (or the single job) runs.
    pub tasks: Vec<Vec<String>>,
}

/// The ledger file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Ledger {
    /// [`crate::app::sweep::Plan::identity`] of the sweep this folder belongs to.
    pub sweep_identity: String,
    /// The sweep file, as given at the first submission.
    pub sweep_file: PathBuf,
    /// The cache folder of the developed flows.
    pub cache: PathBuf,
    pub jobs: Vec<Entry>,
}

impl Ledger {
    pub fn path(out: &Path) -> PathBuf {
        out.join("slurm").join("ledger.json")
    }

    /// The ledger of a sweep folder (`None` when nothing was ever submitted from it).
    pub fn load(out: &Path) -> Result<Option<Ledger>, String> {
        let p = Ledger::path(out);
        match std::fs::read_to_string(&p) {
            Ok(t) => serde_json::from_str(&t).map(Some).map_err(|e| {
                format!(
                    "{}:{}:{}: corrupt ledger: {e}",
                    p.display(),
                    e.line(),
                    e.column()
                )
            }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(format!("cannot read {}: {e}", p.display())),
        }
    }

    pub fn save(&self, out: &Path) -> Result<(), String> {
        let p = Ledger::path(out);
        write_atomic(
            &p,
            serde_json::to_string_pretty(self)
                .unwrap_or_default()
                .as_bytes(),
        )
        .map_err(|e| format!("writing {}: {e}", p.display()))
    }

    /// The round a new submission gets.
    pub fn next_round(&self) -> u32 {
        self.jobs.iter().map(|e| e.round).max().unwrap_or(0) + 1
    }

    /// The entry of a job id.
    pub fn entry(&self, job_id: &str) -> Option<&Entry> {
        self.jobs.iter().find(|e| e.job_id == job_id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ledger_survives_a_round_trip_and_a_corrupt_one_is_an_error() {
        let d = std::env::temp_dir().join(format!("granlift-ledger-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        assert_eq!(Ledger::load(&d).unwrap(), None);
        let l = Ledger {
            sweep_identity: "abc".into(),
            sweep_file: "s.ron".into(),
            cache: "cache".into(),
            jobs: vec![Entry {
                job_id: "12".into(),
                name: "flow-0".into(),
                round: 1,
                script: "x.sh".into(),
                array: false,
                tasks: vec![vec!["flow:0".into()]],
            }],
        };
        std::fs::create_dir_all(d.join("slurm")).unwrap();
        l.save(&d).unwrap();
        assert_eq!(Ledger::load(&d).unwrap(), Some(l.clone()));
        assert_eq!(l.next_round(), 2);
        std::fs::write(Ledger::path(&d), "{ \"jobs\": [").unwrap();
        let e = Ledger::load(&d).unwrap_err();
        assert!(e.contains("corrupt ledger"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
