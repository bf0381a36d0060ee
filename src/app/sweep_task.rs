//! `granlift sweep SWEEP --out DIR --run-task KIND:INDEX[,INDEX...]`: run one flow, reference
//! or intruder case (or several cases one after another) exactly as the local sweep does.
//!
//! This is the one code path that executes a sweep's runs: the local sweep starts it as a
//! subprocess per task (`--jobs` at a time) and every SLURM batch task calls it, so both give
//! the same bits. A task:
//! 1. takes an exclusive lock on `<run folder>/lock` (two sweeps sharing a cache folder wait
//!    for each other instead of writing the same flow twice; the lock goes with the process,
//!    also when it is killed);
//! 2. does nothing more when the folder already holds the finished run;
//! 3. otherwise runs it in this process, continuing from the folder's checkpoint when there
//!    is one (`granlift run --resume`), else from its developed flow (`--from`);
//! 4. writes the done marker `done.json` atomically: the task, the scene's hash, the steps and
//!    the run's summary. The marker, not the scheduler, is the truth about what finished.
//!
//! A signal (SIGUSR1, SIGTERM, SIGINT) stops the run with a checkpoint
//! ([`crate::app::interrupt`]); [`crate::app::slurm::requeue`] turns that into the exit status
//! the batch script acts on.

use crate::app::run::{self, RunError, RunOptions};
use crate::app::sweep::{Kind, Plan, Task, finished};
use crate::output::atomic::write_atomic;
use crate::scene::to_ron;
use crate::sim::checkpoint::scene_hash;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The done marker of a task (`done.json` in its run folder).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct DoneMarker {
    /// `kind:index`.
    pub task: String,
    pub label: String,
    /// [`scene_hash`] of the task's scene.
    pub scene_hash: String,
    /// Steps of the finished run (t = 0 to the scene's duration).
    pub steps: u64,
    /// The run's `summary.json`.
    pub summary: serde_json::Value,
}

/// Name of the marker file in a run folder.
pub const MARKER: &str = "done.json";

/// Whether `t`'s folder holds its done marker for this very scene, or (a folder finished by a
/// sweep from before the markers) a finished run.
pub fn is_done(t: &Task) -> bool {
    let steps = (t.scene.time.duration / t.scene.time.dt).round() as u64;
    if let Ok(text) = std::fs::read_to_string(t.dir.join(MARKER))
        && let Ok(m) = serde_json::from_str::<DoneMarker>(&text)
    {
        return m.scene_hash == scene_hash(&t.scene) && m.steps == steps;
    }
    // a malformed summary is not "done"; running the task then reports it (never overwrites it)
    finished(&t.dir, &t.scene).unwrap_or(false)
}

fn write_marker(t: &Task) -> Result<(), String> {
    let summary = std::fs::read_to_string(t.dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok())
        .unwrap_or(serde_json::Value::Null);
    let m = DoneMarker {
        task: t.id(),
        label: t.label.clone(),
        scene_hash: scene_hash(&t.scene),
        steps: (t.scene.time.duration / t.scene.time.dt).round() as u64,
        summary,
    };
    write_atomic(
        &t.dir.join(MARKER),
        serde_json::to_string_pretty(&m)
            .unwrap_or_default()
            .as_bytes(),
    )
    .map_err(|e| format!("writing {}: {e}", t.dir.join(MARKER).display()))
}

/// Parse `KIND:INDEX[,INDEX...]` (`case:3`, `case:3,4`, `flow:0`).
pub fn parse_ids(s: &str) -> Result<(Kind, Vec<usize>), String> {
    let bad = || {
        format!(
            "invalid --run-task `{s}`: expected KIND:INDEX[,INDEX...] with KIND one of flow, ref, case (e.g. case:3)"
        )
    };
    let (k, rest) = s.split_once(':').ok_or_else(bad)?;
    let kind = Kind::parse(k).ok_or_else(bad)?;
    let ids = rest
        .split(',')
        .map(|x| x.trim().parse::<usize>().map_err(|_| bad()))
        .collect::<Result<Vec<_>, _>>()?;
    if ids.is_empty() {
        return Err(bad());
    }
    Ok((kind, ids))
}

/// How a task ended.
#[derive(Debug, PartialEq)]
pub enum Outcome {
    /// Finished now or before; the marker is written.
    Done,
    /// Stopped by `signal` with a checkpoint at `step`, having started this session at
    /// `first_step`.
    Interrupted {
        signal: Option<i32>,
        first_step: u64,
        step: u64,
    },
}

/// The step of the checkpoint in a run folder, if it has one of this scene.
fn checkpoint_step(dir: &Path, t: &Task) -> Option<u64> {
    crate::sim::checkpoint::read_for(&dir.join("checkpoint.bin"), &t.scene)
        .ok()
        .map(|c| c.meta.step)
}

/// Run one task (see the module documentation).
pub fn run_task(t: &Task, threads: usize, quiet: bool) -> Result<Outcome, String> {
    std::fs::create_dir_all(&t.dir)
        .map_err(|e| format!("cannot create {}: {e}", t.dir.display()))?;
    let lock_path = t.dir.join("lock");
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock_path)
        .map_err(|e| format!("cannot open {}: {e}", lock_path.display()))?;
    if lock.try_lock().is_err() {
        eprintln!(
            "{}: another sweep holds {}; waiting for it",
            t.id(),
            lock_path.display()
        );
        lock.lock()
            .map_err(|e| format!("cannot lock {}: {e}", lock_path.display()))?;
    }
    // before writing input.ron: a folder holding another scene's run keeps its files
    if finished(&t.dir, &t.scene)? {
        write_marker(t)?;
        return Ok(Outcome::Done);
    }
    let input = t.dir.join("input.ron");
    write_atomic(&input, to_ron(&t.scene).as_bytes()).map_err(|e| e.to_string())?;
    // the scene as `granlift run input.ron` reads it (validated, with its warnings)
    let (scene, _, _) =
        crate::scene::load(&input).map_err(|e| format!("{:?}", miette::Report::new(e)))?;
    let resume = t.dir.join("checkpoint.bin").exists() && t.dir.join("thermo.csv").exists();
    let first_step = if resume {
        let s = checkpoint_step(&t.dir, t).unwrap_or(0);
        eprintln!(
            "{}: resuming {} from its checkpoint at step {s}",
            t.id(),
            t.label
        );
        s
    } else {
        let s = t
            .from
            .as_ref()
            .and_then(|f| checkpoint_step(f, t))
            .unwrap_or(0);
        eprintln!("{}: starting {} at step {s}", t.id(), t.label);
        s
    };
    let opts = RunOptions {
        out: t.dir.clone(),
        duration: None,
        threads,
        quiet,
        resume,
        // a task restarted from scratch replaces whatever an earlier attempt left
        force: !resume,
        stop_after_steps: None,
        from: if resume { None } else { t.from.clone() },
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start {threads} threads: {e}"))?;
    match pool.install(|| run::run(scene, &input, &opts)) {
        Ok(_) => {
            write_marker(t)?;
            eprintln!("{}: done {}", t.id(), t.label);
            Ok(Outcome::Done)
        }
        Err(RunError::Interrupted { signal, step, .. }) => Ok(Outcome::Interrupted {
            signal,
            first_step,
            step,
        }),
        Err(e) => Err(format!("{}: {e}", t.label)),
    }
}

/// Run the tasks `ids` of `kind` one after another; stops at the first interruption.
pub fn run_tasks(
    plan: &Plan,
    kind: Kind,
    ids: &[usize],
    threads: usize,
    quiet: bool,
) -> Result<Outcome, String> {
    for &i in ids {
        let t = plan.task(kind, i)?;
        match run_task(t, threads, quiet)? {
            Outcome::Done => {}
            o => return Ok(o),
        }
    }
    Ok(Outcome::Done)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn task_ids_parse_and_bad_ones_say_what_is_allowed() {
        assert_eq!(parse_ids("case:3").unwrap(), (Kind::Case, vec![3]));
        assert_eq!(parse_ids("case:3,4").unwrap(), (Kind::Case, vec![3, 4]));
        assert_eq!(parse_ids("flow:0").unwrap(), (Kind::Flow, vec![0]));
        assert_eq!(parse_ids("ref:2").unwrap(), (Kind::Reference, vec![2]));
        for bad in ["case", "cases:1", "case:", "case:x", "case:-1"] {
            let e = parse_ids(bad).unwrap_err();
            assert!(e.contains("flow, ref, case"), "{bad}: {e}");
        }
    }
}
