//! Running the tasks of a sweep: each as a subprocess of this binary
//! (`granlift sweep SWEEP --run-task KIND:INDEX`, the entry a SLURM batch task calls too),
//! `jobs` at a time; a task whose folder holds its finished run is skipped.

use super::SweepOptions;
use super::plan::{Plan, Task, finished};
use crate::output::atomic::write_atomic;
use crate::scene::to_ron;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Write a task's `input.ron`; `None` when its folder already holds the finished run.
pub(super) fn prepare(t: &Task) -> Result<Option<&Task>, String> {
    std::fs::create_dir_all(&t.dir)
        .map_err(|e| format!("cannot create {}: {e}", t.dir.display()))?;
    // before writing input.ron: a folder holding another scene's run keeps its files
    if finished(&t.dir, &t.scene)? {
        return Ok(None);
    }
    write_atomic(&t.dir.join("input.ron"), to_ron(&t.scene).as_bytes())
        .map_err(|e| e.to_string())?;
    Ok(Some(t))
}

/// Run tasks, `jobs` at a time, each as `granlift sweep SWEEP --run-task KIND:INDEX` (the
/// entry a SLURM batch task calls too, [`crate::app::sweep_task`]); returns the failures.
pub(super) fn run_jobs(
    sweep: &Path,
    plan: &Plan,
    list: Vec<&Task>,
    opts: &SweepOptions,
) -> Vec<String> {
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("granlift"));
    let mut pending = list.into_iter();
    let mut running: Vec<(String, std::process::Child)> = vec![];
    let mut failures = vec![];
    loop {
        while running.len() < opts.jobs.max(1) {
            let Some(j) = pending.next() else { break };
            let mut cmd = Command::new(&exe);
            cmd.arg("sweep")
                .arg(sweep)
                .arg("--out")
                .arg(&plan.out)
                .arg("--cache")
                .arg(&plan.cache)
                .arg("--quiet")
                .arg("--threads")
                .arg(opts.threads.to_string())
                .arg("--run-task")
                .arg(j.id());
            if opts.allow_large {
                cmd.arg("--allow-large");
            }
            // the task re-reads the sweep: it gets the same overrides
            for a in &opts.sets {
                cmd.arg("--set").arg(a);
            }
            if !opts.quiet {
                eprintln!("sweep: start {}", j.label);
            }
            match cmd.stderr(std::process::Stdio::piped()).spawn() {
                Ok(c) => running.push((j.label.clone(), c)),
                Err(e) => failures.push(format!("{}: cannot start: {e}", j.label)),
            }
        }
        if running.is_empty() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
        let mut k = 0;
        while k < running.len() {
            if let Ok(Some(st)) = running[k].1.try_wait() {
                let (label, child) = running.remove(k);
                let err = child
                    .wait_with_output()
                    .map(|o| String::from_utf8_lossy(&o.stderr).to_string())
                    .unwrap_or_default();
                if st.success() {
                    if !opts.quiet {
                        eprintln!("sweep: done {label}");
                    }
                } else {
                    failures.push(format!("{label}: {err}"));
                }
            } else {
                k += 1;
            }
        }
    }
    failures
}
