//! `granlift sweep SWEEP.ron [--out DIR] [--jobs N]`: the lift experiment over intruder sizes,
//! density ratios, chute angles, heights and seeds.
//!
//! For every (θ, seed) the base scene is developed once from its packing (`dev`), then a
//! reference run continues it with the point probe at y0 for every d_I of the sweep and the CG
//! profiles (`ref`). Every case starts from the developed state with its intruder inserted
//! (warm-up reuse), discards `equilibrate` seconds, and measures for `measure` seconds.
//! Developed states are cached by the hash of their scene under `<out>/../cache/` (or
//! `--cache`), so a later sweep with the same base reuses them.
//!
//! Runs are subprocesses of this binary, `jobs` at a time, each with `threads` threads.
//! Resumable: a finished run (its `summary.json` records all steps) is skipped, an interrupted
//! one (a checkpoint, no complete summary) continues with `--resume`. Results: `sweep.csv`
//! (one row per case), `lift_<case>.json`, and the figures (`granlift plot`).
//!
//! The concepts, one file each: `file.rs` (the sweep file's schema, loading and validation),
//! `cases.rs` (the cases and the scenes derived for them: developing, reference and case
//! runs), `plan.rs` (every task of a sweep and when one is finished), `jobs.rs` (running tasks
//! as subprocesses), `collect.rs` (evaluating the finished cases) and `table.rs` (`sweep.csv`
//! and `sweep_seeds.csv`). The plan printout, the task entry and the checks of the derived
//! scenes are `sweep_plan.rs` and `sweep_task.rs` beside this folder; the file's checks are `check.rs`, its SLURM section `slurm_site.rs`.

mod cases;
pub mod check;
mod collect;
mod file;
mod jobs;
mod plan;
pub mod slurm_site;
mod table;

pub use cases::{Case, case_scene, cases, dev_scene, ref_scene};
pub use collect::collect;
pub use file::{Sweep, load_inputs, load_sweep, load_sweep_with};
pub use plan::{Kind, PLAN_RATE, Plan, Task, finished, same_scene};
pub use table::{COLUMNS, SEED_COLUMNS, seed_table, write_table};

use crate::lift::experiment::LiftResult;
use jobs::{prepare, run_jobs};
use std::path::{Path, PathBuf};

/// Sweep options from the command line.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Only print the run folders (developed states, references, cases) and stop.
    pub plan: bool,
    pub out: PathBuf,
    pub jobs: usize,
    pub threads: usize,
    pub cache: Option<PathBuf>,
    pub quiet: bool,
    /// `--set` arguments: `sweep.KEY=VALUE` changes the sweep file, any other key the base
    /// scene (and so every scene derived from it, and their cache hashes).
    pub sets: Vec<String>,
    /// `--allow-large`, passed on to every run.
    pub allow_large: bool,
}

/// Run (or continue) a sweep.
pub fn run_sweep(path: &Path, opts: &SweepOptions) -> Result<Vec<LiftResult>, String> {
    let plan = Plan::load(
        path,
        &opts.out,
        opts.cache.as_deref(),
        &opts.sets,
        opts.allow_large,
    )?;
    std::fs::create_dir_all(&opts.out).map_err(|e| e.to_string())?;
    if opts.plan {
        print!("{}", crate::app::sweep_plan::plan_text(&plan));
        return Ok(vec![]);
    }
    // 1. developed states, cached by scene hash
    let mut jobs = vec![];
    for t in &plan.flows {
        jobs.extend(prepare(t)?);
    }
    let mut failures = run_jobs(path, &plan, jobs, opts);
    if !failures.is_empty() {
        return Err(failures.join("\n"));
    }
    // 2. reference runs and cases, all from the developed states
    let mut jobs = vec![];
    for t in plan.refs.iter().chain(&plan.runs) {
        jobs.extend(prepare(t)?);
    }
    failures.extend(run_jobs(path, &plan, jobs, opts));
    // 3. evaluate the finished cases
    let (results, _missing) = collect(&plan, opts.threads, &mut failures)?;
    if failures.is_empty() {
        Ok(results)
    } else {
        Err(failures.join("\n"))
    }
}
