//! Submitting a sweep's jobs with `sbatch --parsable`, recording each accepted job id in the
//! ledger before the next submission, so a submission cut off half-way is recorded exactly.
//! `--dry-run` prints the scripts and the sbatch lines and submits (and writes) nothing.

use super::jobs::{Dep, JobKind, plan_jobs};
use super::ledger::{Entry, Ledger};
use super::script::{self, Context};
use crate::app::sweep::Plan;
use crate::app::sweep::slurm_site::Site;
use crate::app::sweep_task::is_done;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What `--slurm` was asked to do.
#[derive(Debug, Clone)]
pub struct SubmitOptions {
    pub sweep: PathBuf,
    pub threads: usize,
    pub site: Site,
    pub dry_run: bool,
    pub quiet: bool,
}

/// What a submission did.
#[derive(Debug, Default)]
pub struct Submitted {
    /// (job name, job id, sweep tasks) of each accepted job.
    pub jobs: Vec<(String, String, Vec<String>)>,
    pub already_done: usize,
    pub in_queue: usize,
}

fn absolute(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| {
        std::env::current_dir()
            .map(|d| d.join(p))
            .unwrap_or_else(|_| p.to_path_buf())
    })
}

/// The MaxArraySize of the cluster (`scontrol show config`); SLURM's default 1001 when it
/// cannot be read. Array indices must stay below it.
fn max_array_size() -> usize {
    Command::new("scontrol")
        .args(["show", "config"])
        .output()
        .ok()
        .and_then(|o| {
            String::from_utf8_lossy(&o.stdout).lines().find_map(|l| {
                let (k, v) = l.split_once('=')?;
                (k.trim() == "MaxArraySize")
                    .then(|| v.trim().parse::<usize>().ok())
                    .flatten()
            })
        })
        .unwrap_or(1001)
}

/// Check that `out` belongs to this sweep (or to none yet) and return its ledger.
pub fn ledger_for(plan: &Plan, sweep: &Path) -> Result<Ledger, String> {
    let identity = plan.identity();
    match Ledger::load(&plan.out)? {
        Some(l) if l.sweep_identity != identity => Err(format!(
            "{} was written by a different sweep (ledger {}: sweep {}, identity {}; this sweep's is {identity}). \
             Use another --out folder for this sweep, or remove the old folder",
            plan.out.display(),
            Ledger::path(&plan.out).display(),
            l.sweep_file.display(),
            l.sweep_identity
        )),
        Some(l) => Ok(l),
        None => Ok(Ledger {
            sweep_identity: identity,
            sweep_file: absolute(sweep),
            cache: absolute(&plan.cache),
            jobs: vec![],
        }),
    }
}

/// Submit the sweep's missing work (see [`super::jobs`]).
pub fn submit(plan: &Plan, opts: &SubmitOptions) -> Result<Submitted, String> {
    let site = plan
        .sweep
        .slurm
        .clone()
        .unwrap_or_default()
        .overridden_by(&opts.site);
    site.validate()?;
    if !opts.dry_run && super::which("sbatch").is_none() {
        return Err(
            "sbatch is not on PATH: --slurm needs SLURM's client commands (sbatch, squeue, scontrol) \
             on the machine it runs on (a cluster's login node). Use --dry-run to see the scripts, \
             or run the sweep here without --slurm"
                .into(),
        );
    }
    let mut ledger = ledger_for(plan, &opts.sweep)?;
    // a folder holding another scene's finished run stops the submission here (its batch
    // task would only fail on it; crate::app::sweep::same_scene)
    for t in plan.all() {
        crate::app::sweep::same_scene(&t.dir, &t.scene)?;
    }
    // the queue first, then the markers: a job that ends in between is seen as done
    let queue = if opts.dry_run && super::which("squeue").is_none() {
        vec![]
    } else {
        super::queue::read()?
    };
    let queued = super::queue::tasks_in_queue(&ledger, &queue);
    let done = |t: &crate::app::sweep::Task| is_done(t);
    let jobs = plan_jobs(
        plan,
        &done,
        &queued,
        site.cases_per_task.unwrap_or(1),
        if opts.dry_run { 1001 } else { max_array_size() },
        opts.threads,
    );
    let mut result = Submitted {
        already_done: plan.all().filter(|t| is_done(t)).count(),
        in_queue: queued.len(),
        ..Submitted::default()
    };
    let ctx = Context {
        exe: std::env::current_exe()
            .map_err(|e| format!("cannot find the granlift binary: {e}"))?,
        sweep: absolute(&opts.sweep),
        out: absolute(&plan.out),
        cache: absolute(&plan.cache),
        sweep_name: plan.sweep.name.clone(),
        threads: opts.threads,
        site,
        round: ledger.next_round(),
    };
    if !opts.dry_run && !jobs.is_empty() {
        for d in [ctx.out.join("slurm").join("logs"), ctx.cache.clone()] {
            std::fs::create_dir_all(&d)
                .map_err(|e| format!("cannot create {}: {e}", d.display()))?;
        }
        // the folders the tasks write, so their log and lock files have a place
        for t in plan.all() {
            std::fs::create_dir_all(&t.dir)
                .map_err(|e| format!("cannot create {}: {e}", t.dir.display()))?;
        }
    }
    let mut ids: Vec<String> = vec![];
    for (k, job) in jobs.iter().enumerate() {
        let resolve = |deps: &[Dep]| -> Vec<String> {
            deps.iter()
                .map(|d| match d {
                    Dep::Queued(id) => id.clone(),
                    Dep::New(i) if opts.dry_run => format!("<{}>", jobs[*i].name),
                    Dep::New(i) => ids[*i].clone(),
                })
                .collect()
        };
        let path = script::path(&ctx, job);
        let text = script::script(&ctx, job);
        let args = script::sbatch_args(&path, &resolve(&job.after_ok), &resolve(&job.after_any));
        if opts.dry_run {
            println!("#### {}\n{text}", path.display());
            println!(
                "sbatch {}\n",
                args.iter()
                    .map(|a| script::quote(a))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            ids.push(format!("<{}>", job.name));
            continue;
        }
        crate::output::atomic::write_atomic(&path, text.as_bytes())
            .map_err(|e| format!("writing {}: {e}", path.display()))?;
        let o = Command::new("sbatch")
            .args(&args)
            .output()
            .map_err(|e| format!("cannot run sbatch: {e}"))?;
        let stdout = String::from_utf8_lossy(&o.stdout);
        let id = stdout
            .trim()
            .split(';')
            .next()
            .unwrap_or("")
            .trim()
            .to_string();
        if !o.status.success() || id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
            let before = if k == 0 {
                "nothing was submitted".to_string()
            } else {
                format!(
                    "the {k} job(s) submitted before it are recorded in {}; running the same command again submits the rest",
                    Ledger::path(&plan.out).display()
                )
            };
            return Err(format!(
                "sbatch refused job {} ({}): {}{}\n{before}",
                job.name,
                path.display(),
                String::from_utf8_lossy(&o.stderr).trim(),
                if o.status.success() {
                    format!(" (unexpected output `{}`)", stdout.trim())
                } else {
                    String::new()
                }
            ));
        }
        ledger.jobs.push(Entry {
            job_id: id.clone(),
            name: job.name.clone(),
            round: ctx.round,
            script: path.clone(),
            array: job.array,
            tasks: job.tasks.clone(),
        });
        ledger.save(&plan.out)?;
        if !opts.quiet {
            eprintln!(
                "submitted {} as job {id}: {}",
                job.name,
                if job.kind == JobKind::Collect {
                    "collect".to_string()
                } else {
                    job.tasks
                        .iter()
                        .map(|t| t.join(","))
                        .collect::<Vec<_>>()
                        .join(" ")
                }
            );
        }
        ids.push(id.clone());
        result.jobs.push((
            job.name.clone(),
            id,
            job.tasks.iter().flatten().cloned().collect(),
        ));
    }
    Ok(result)
}
