//! The batch scripts of a SLURM sweep, written readable under `DIR/slurm/`: the `#SBATCH`
//! options, the site preamble, and the one granlift command the job (or array task) runs.
//!
//! granlift runs in the background and the script `wait`s for it, so that the early warning
//! (`--signal=B:USR1@S`, sent to the batch shell only) is trapped at once and forwarded; a
//! shell runs a trap only after its foreground child returns. When granlift exits with
//! [`super::requeue::EXIT_REQUEUE`] (checkpointed after the warning), the script requeues the
//! job in place: `scontrol requeue $SLURM_JOB_ID` keeps the job id, so dependencies on it stay
//! valid, and the next allocation resumes from the checkpoint.

use super::jobs::{JobKind, JobSpec};
use super::requeue::EXIT_REQUEUE;
use crate::app::sweep::slurm_site::{self as site, Site};
use std::path::{Path, PathBuf};

/// What every script of a sweep shares.
#[derive(Debug, Clone)]
pub struct Context {
    /// The granlift binary (absolute).
    pub exe: PathBuf,
    /// The sweep file, output and cache folders (absolute).
    pub sweep: PathBuf,
    pub out: PathBuf,
    pub cache: PathBuf,
    pub sweep_name: String,
    pub threads: usize,
    pub site: Site,
    pub round: u32,
}

/// Quote a word for bash (single quotes).
pub fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./:=,%@+".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

fn q(p: &Path) -> String {
    quote(&p.to_string_lossy())
}

/// The time limit of a job: `--time`, or its estimate × 3 (cluster cores are often slower
/// than the estimate's, and a busy node shares them) + the warning lead + 5 minutes.
pub fn time_limit(job: &JobSpec, site: &Site) -> String {
    if let Some(t) = &site.time {
        return t.clone();
    }
    let lead = site.signal_lead_s.unwrap_or(site::SIGNAL_LEAD_S) as f64;
    site::format_time((3.0 * job.estimate_s + lead + 300.0).ceil() as u64)
}

/// The memory of a job: `--mem`, or its estimate × 1.5 + 256 MB.
pub fn memory(job: &JobSpec, site: &Site) -> String {
    if let Some(m) = &site.mem {
        return m.clone();
    }
    format!("{:.0}M", (1.5 * job.memory_bytes / 1e6 + 256.0).ceil())
}

/// The log file pattern of a job.
pub fn log_pattern(ctx: &Context, job: &JobSpec) -> PathBuf {
    let name = if job.array {
        format!("r{}_{}_%A_%a.out", ctx.round, job.name)
    } else {
        format!("r{}_{}_%j.out", ctx.round, job.name)
    };
    ctx.out.join("slurm").join("logs").join(name)
}

/// The script's path.
pub fn path(ctx: &Context, job: &JobSpec) -> PathBuf {
    ctx.out
        .join("slurm")
        .join(format!("r{}_{}.sh", ctx.round, job.name))
}

/// The batch script of `job`.
pub fn script(ctx: &Context, job: &JobSpec) -> String {
    let site = &ctx.site;
    let mut s = String::from("#!/bin/bash\n");
    s += &format!(
        "# granlift sweep `{}`, submission round {}: {}\n",
        ctx.sweep_name, ctx.round, job.name
    );
    s += &format!("# {}\n", job.about);
    s += "# Written by `granlift sweep --slurm`; the done markers (done.json in each run folder)\n";
    s += "# are the record of what finished, `granlift sweep --status` reads them.\n";
    s += &format!(
        "#SBATCH --job-name={}\n",
        quote(&format!("gl-{}-{}", ctx.sweep_name, job.name))
    );
    s += &format!("#SBATCH --output={}\n", q(&log_pattern(ctx, job)));
    // a requeued job starts its log again unless it appends
    s += "#SBATCH --open-mode=append\n";
    if job.array {
        let n = job.tasks.len();
        let range = if n == 1 {
            "0".to_string()
        } else {
            format!("0-{}", n - 1)
        };
        match site.max_running {
            Some(m) => s += &format!("#SBATCH --array={range}%{m}\n"),
            None => s += &format!("#SBATCH --array={range}\n"),
        }
    }
    if job.kind == JobKind::Collect {
        s += "#SBATCH --cpus-per-task=1\n";
        s += "#SBATCH --time=00:30:00\n";
    } else {
        let lead = site.signal_lead_s.unwrap_or(site::SIGNAL_LEAD_S);
        s += &format!("#SBATCH --cpus-per-task={}\n", ctx.threads);
        s += &format!(
            "# estimated {:.0} s per task (granlift check's throughput)\n#SBATCH --time={}\n",
            job.estimate_s,
            time_limit(job, site)
        );
        s += &format!("#SBATCH --mem={}\n", memory(job, site));
        s += "#SBATCH --requeue\n";
        s += &format!("#SBATCH --signal=B:USR1@{lead}\n");
    }
    // a dependency that can never be met cancels the job instead of leaving it pending
    s += "#SBATCH --kill-on-invalid-dep=yes\n";
    for (k, v) in [
        ("partition", &site.partition),
        ("account", &site.account),
        ("qos", &site.qos),
        ("constraint", &site.constraint),
    ] {
        if let Some(v) = v {
            s += &format!("#SBATCH --{k}={}\n", quote(v));
        }
    }
    for a in &site.sbatch_args {
        s += &format!("#SBATCH {a}\n");
    }
    s += "\nset -u\n";
    if let Some(p) = &site.preamble {
        s += "# site preamble\n";
        s += p.trim_end();
        s += "\n";
    }
    let mut cmd = format!(
        "{} sweep {} --out {} --cache {} --quiet",
        q(&ctx.exe),
        q(&ctx.sweep),
        q(&ctx.out),
        q(&ctx.cache)
    );
    if job.kind == JobKind::Collect {
        cmd += " --collect";
        s += &format!("\n{cmd}\n");
        return s;
    }
    cmd += &format!(
        " --threads {} --max-requeues {}",
        ctx.threads,
        site.max_requeues.unwrap_or(site::MAX_REQUEUES)
    );
    if job.array {
        s += "\n# the sweep tasks of each array task ($SLURM_ARRAY_TASK_ID)\nTASKS=(";
        let items: Vec<String> = job.tasks.iter().map(|t| t.join(",")).collect();
        s += &items.join(" ");
        s += ")\nTASK=${TASKS[$SLURM_ARRAY_TASK_ID]}\n";
    } else {
        s += &format!("\nTASK={}\n", job.tasks[0].join(","));
    }
    s += &format!(
        r#"echo "$(date -u +%FT%TZ) job $SLURM_JOB_ID on $(hostname): $TASK (restart ${{SLURM_RESTART_COUNT:-0}})"
pid=
# forward the early warning (SIGUSR1) and SIGTERM to granlift, which checkpoints
trap '[ -n "$pid" ] && kill -USR1 "$pid" 2>/dev/null' USR1
trap '[ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null' TERM
{cmd} --run-task "$TASK" &
pid=$!
# a trapped signal ends `wait` early: wait until granlift itself has ended
while kill -0 "$pid" 2>/dev/null; do wait "$pid"; done
wait "$pid"
rc=$?
echo "$(date -u +%FT%TZ) granlift exited with $rc"
if [ "$rc" -eq {EXIT_REQUEUE} ]; then
    # checkpointed after the time-limit warning: requeue in place (same job id)
    scontrol requeue "$SLURM_JOB_ID" && exit 0
    echo "scontrol requeue $SLURM_JOB_ID failed; resubmit with granlift sweep --slurm" >&2
fi
exit "$rc"
"#
    );
    s
}

/// The sbatch command line of a job, given the ids of its dependencies.
pub fn sbatch_args(script: &Path, after_ok: &[String], after_any: &[String]) -> Vec<String> {
    let mut a = vec!["--parsable".to_string()];
    let mut deps = vec![];
    if !after_ok.is_empty() {
        deps.push(format!("afterok:{}", after_ok.join(":")));
    }
    if !after_any.is_empty() {
        deps.push(format!("afterany:{}", after_any.join(":")));
    }
    if !deps.is_empty() {
        a.push(format!("--dependency={}", deps.join(",")));
    }
    a.push(script.to_string_lossy().to_string());
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_quoted_for_bash_only_when_needed() {
        assert_eq!(quote("/a/b-c.ron"), "/a/b-c.ron");
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), r"'it'\''s'");
        assert_eq!(quote(""), "''");
    }

    #[test]
    fn dependencies_go_on_the_sbatch_line() {
        let a = sbatch_args(Path::new("x.sh"), &["1".into(), "2".into()], &["3".into()]);
        assert_eq!(
            a,
            ["--parsable", "--dependency=afterok:1:2,afterany:3", "x.sh"]
        );
        assert_eq!(
            sbatch_args(Path::new("x.sh"), &[], &[]),
            ["--parsable", "x.sh"]
        );
    }
}
