//! Carrying out the SLURM modes of `granlift sweep`: `--slurm` (submit), `--status`,
//! `--run-task` (one task, what a batch task runs) and `--collect` (the collect job).

use super::ledger::Ledger;
use super::requeue;
use super::submit::{SubmitOptions, submit};
use crate::app::failure::Failure;
use crate::app::slurm_args::SlurmArgs;
use crate::app::sweep::Plan;
use crate::app::sweep_task::{self, Outcome};
use crate::output::atomic::write_atomic;
use std::path::{Path, PathBuf};

fn error(what: impl std::fmt::Display) -> Failure {
    Failure {
        code: 1,
        message: Some(format!("error: {what}")),
    }
}

/// Carry out a SLURM mode; `Ok(false)` when none was asked for (a local sweep).
// the `sweep` command's own arguments, handed over as clap parsed them
#[allow(clippy::too_many_arguments)]
pub fn execute(
    sweep: &Path,
    out: Option<PathBuf>,
    threads: Option<usize>,
    cache: Option<PathBuf>,
    quiet: bool,
    args: &SlurmArgs,
    scene_args: &crate::app::cli::SceneArgs,
    default_out: impl Fn() -> PathBuf,
) -> Result<bool, Failure> {
    if !(args.slurm || args.status || args.run_task.is_some() || args.collect) {
        return Ok(false);
    }
    // the batch scripts re-read the sweep file as it is: an override on the command line would
    // reach the submitting process only, so it is refused (the local sweep passes its
    // overrides on to each task's `--run-task`)
    if args.slurm && !scene_args.set.is_empty() {
        return Err(Failure {
            code: 2,
            message: Some(
                "error: --set cannot be combined with --slurm (the batch tasks read the sweep \
                 file as it is): write the change into the sweep file or its base scene"
                    .into(),
            ),
        });
    }
    // `granlift sweep DIR --status`: the sweep file and cache from DIR's ledger
    let (sweep, out, cache) = if sweep.is_dir() {
        let l = Ledger::load(sweep).map_err(error)?.ok_or_else(|| {
            error(format!(
                "{} is a folder without a SLURM ledger ({}): give the sweep file and --out",
                sweep.display(),
                Ledger::path(sweep).display()
            ))
        })?;
        (
            l.sweep_file,
            sweep.to_path_buf(),
            Some(cache.unwrap_or(l.cache)),
        )
    } else {
        (sweep.to_path_buf(), out.unwrap_or_else(default_out), cache)
    };
    let plan = Plan::load(
        &sweep,
        &out,
        cache.as_deref(),
        &scene_args.set,
        scene_args.allow_large,
    )
    .map_err(|e| Failure {
        code: 2,
        message: Some(format!("error: {e}")),
    })?;
    let threads = threads.unwrap_or(1).max(1);
    if let Some(ids) = &args.run_task {
        let (kind, ids) = sweep_task::parse_ids(ids).map_err(|e| Failure {
            code: 2,
            message: Some(format!("error: {e}")),
        })?;
        return match sweep_task::run_tasks(&plan, kind, &ids, threads, quiet).map_err(error)? {
            Outcome::Done => Ok(true),
            Outcome::Interrupted {
                signal,
                first_step,
                step,
            } => {
                let (code, msg) = requeue::after_signal(
                    signal,
                    first_step,
                    step,
                    requeue::restart_count(),
                    args.max_requeues
                        .unwrap_or(crate::app::sweep::slurm_site::MAX_REQUEUES),
                );
                Err(Failure {
                    code,
                    message: Some(msg),
                })
            }
        };
    }
    if args.collect {
        let mut failures = vec![];
        let (results, missing) =
            crate::app::sweep::collect(&plan, threads, &mut failures).map_err(error)?;
        let mut text = format!(
            "# granlift sweep {}: the {} of {} cases without a result when the collect ran (task, folder, why)\n",
            plan.sweep.name,
            missing.len(),
            plan.runs.len()
        );
        for m in &missing {
            text += m;
            text += "\n";
        }
        write_atomic(&plan.out.join("missing.txt"), text.as_bytes()).map_err(error)?;
        eprintln!(
            "collect: {} cases in {}, {} missing (missing.txt)",
            results.len(),
            plan.out.join("sweep.csv").display(),
            missing.len()
        );
        for f in failures {
            eprintln!("{f}");
        }
        return Ok(true);
    }
    if args.status {
        let ledger = Ledger::load(&plan.out).map_err(error)?;
        if let Some(l) = &ledger
            && l.sweep_identity != plan.identity()
        {
            return Err(error(format!(
                "{} was written by a different sweep ({}); give that sweep file",
                plan.out.display(),
                l.sweep_file.display()
            )));
        }
        let (queued, note) = match super::queue::read() {
            Ok(rows) => (
                ledger
                    .as_ref()
                    .map(|l| super::queue::tasks_in_queue(l, &rows))
                    .unwrap_or_default(),
                None,
            ),
            Err(e) => (Default::default(), Some(e)),
        };
        let lines = super::status::status(&plan, ledger.as_ref(), &queued);
        print!("{}", super::status::report(&lines, note.as_deref()));
        return Ok(true);
    }
    // --slurm
    let site = args.site().map_err(|e| Failure {
        code: 2,
        message: Some(format!("error: {e}")),
    })?;
    let opts = SubmitOptions {
        sweep: sweep.clone(),
        threads,
        site,
        dry_run: args.dry_run,
        quiet,
    };
    let r = submit(&plan, &opts).map_err(error)?;
    if args.dry_run {
        return Ok(true);
    }
    let total = plan.all().count();
    if r.jobs.is_empty() {
        if r.already_done == total {
            println!("all {total} tasks are done; collecting here");
            let mut failures = vec![];
            crate::app::sweep::collect(&plan, threads, &mut failures).map_err(error)?;
            println!("{}", plan.out.join("sweep.csv").display());
        } else {
            println!(
                "nothing to submit: {} of {total} tasks done, {} pending or running",
                r.already_done, r.in_queue
            );
        }
    } else {
        for (name, id, tasks) in &r.jobs {
            println!("{id} {name} {}", tasks.join(" "));
        }
        println!(
            "submitted {} jobs ({} tasks already done, {} in the queue); watch with: granlift sweep {} --status",
            r.jobs.len(),
            r.already_done,
            r.in_queue,
            plan.out.display()
        );
    }
    Ok(true)
}
