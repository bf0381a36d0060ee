//! `granlift sweep --slurm` against a real SLURM: a one-node cluster on loopback
//! (`tests/slurm/cluster.sh`, slurmctld + slurmd with the configuration in
//! `tests/slurm/slurm.conf.in`, non-default ports, all state under a temp dir), started by this
//! test and stopped by its daemons' pids whatever happens (a Drop guard). If the daemons do not
//! come up the test fails with their logs; it never skips. `.ci/run` installs Debian's
//! `slurm-wlm` when it is missing.
//!
//! One test walks a sweep of three cases through everything a cluster does to jobs, in order
//! (one cluster, stages that build on each other): the errors for a missing sbatch and a bad
//! partition, `--status` before, during and after, `scancel` of a running case, the early
//! warning (SIGUSR1: requeue in place, resume), a SIGKILLed case, the resubmission of exactly
//! the two unfinished cases, which resume from their checkpoints, and `sweep.csv` equal bit for
//! bit to the local `--jobs 1` sweep. A test against a real time limit (minutes) is opt-in:
//! `cargo test --release --test slurm_cluster -- --ignored`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The tests share the machine's one loopback cluster setup: one at a time.
static ONE_CLUSTER: Mutex<()> = Mutex::new(());

const SWEEP: &str = "scenes/tests/sweep_slurm.ron";

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_granlift")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn text(o: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A running loopback cluster; dropping it cancels its jobs and stops its daemons.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
}

impl Cluster {
    fn start(name: &str) -> Cluster {
        let dir =
            std::env::temp_dir().join(format!("granlift-slurm-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        // ports away from SLURM's defaults (6817/6818), different per test process
        let port = 20000 + (std::process::id() % 10000) * 2;
        let c = Cluster {
            conf: dir.join("slurm.conf"),
            dir,
        };
        let o = Command::new(root().join("tests/slurm/cluster.sh"))
            .arg("start")
            .arg(&c.dir)
            .arg(port.to_string())
            .arg((port + 1).to_string())
            .output()
            .expect("cannot run tests/slurm/cluster.sh");
        assert!(
            o.status.success(),
            "the SLURM daemons did not come up (slurm-wlm installed? `.ci/run` installs it):\n{}",
            text(&o)
        );
        c
    }

    /// A SLURM client command against this cluster.
    fn slurm(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", &self.conf);
        c
    }

    /// granlift against this cluster, in the repository root.
    fn granlift(&self) -> Command {
        let mut c = self.slurm(bin());
        c.current_dir(root());
        c
    }

    fn run(&self, program: &str, args: &[&str]) -> String {
        let o = self.slurm(program).args(args).output().unwrap();
        assert!(o.status.success(), "{program} {args:?}: {}", text(&o));
        String::from_utf8_lossy(&o.stdout).to_string()
    }

    /// `squeue -r`: (job, own id, state) per job and array task.
    fn queue(&self) -> Vec<(String, String, String)> {
        self.run("squeue", &["-h", "-r", "-o", "%i|%A|%T"])
            .lines()
            .filter_map(|l| {
                let v: Vec<&str> = l.split('|').collect();
                (v.len() == 3).then(|| (v[0].into(), v[1].into(), v[2].into()))
            })
            .collect()
    }

    fn logs(&self) -> String {
        let mut s = String::new();
        for f in ["slurmctld.log", "slurmd.log"] {
            s += &format!(
                "==== {f}\n{}\n",
                std::fs::read_to_string(self.dir.join(f)).unwrap_or_default()
            );
        }
        s
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        // end the jobs first, so no granlift outlives its cluster, then the daemons by pid
        let _ = self
            .slurm("scancel")
            .arg("--full")
            .arg("--user")
            .arg(whoami())
            .status();
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_secs(20)
            && self
                .slurm("squeue")
                .args(["-h"])
                .output()
                .is_ok_and(|o| o.status.success() && !o.stdout.is_empty())
        {
            std::thread::sleep(Duration::from_millis(200));
        }
        for f in ["slurmd.pid", "slurmctld.pid"] {
            if let Ok(p) = std::fs::read_to_string(self.dir.join(f))
                && let Ok(pid) = p.trim().parse::<i32>()
            {
                let _ = Command::new("kill").arg(pid.to_string()).status();
            }
        }
    }
}

fn whoami() -> String {
    String::from_utf8_lossy(&Command::new("id").arg("-un").output().unwrap().stdout)
        .trim()
        .to_string()
}

/// Wait for `what` (at most `secs` seconds), failing with the cluster's logs.
fn wait_for(c: &Cluster, secs: u64, what: &str, mut done: impl FnMut() -> bool) {
    let t0 = Instant::now();
    while !done() {
        assert!(
            t0.elapsed() < Duration::from_secs(secs),
            "timed out after {secs} s waiting for {what}; queue {:?}\n{}",
            c.queue(),
            c.logs()
        );
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// All the batch logs of a sweep folder, concatenated, with their names.
fn batch_logs(out: &Path) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = std::fs::read_dir(out.join("slurm/logs"))
        .map(|rd| {
            rd.flatten()
                .map(|e| {
                    (
                        e.file_name().to_string_lossy().to_string(),
                        std::fs::read_to_string(e.path()).unwrap_or_default(),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The log of the batch task that runs `task` (`case:1`) in `round`.
fn log_of(out: &Path, round: u32, task: &str) -> String {
    batch_logs(out)
        .into_iter()
        .filter(|(n, l)| n.starts_with(&format!("r{round}_")) && l.contains(&format!(": {task} (")))
        .map(|(_, l)| l)
        .collect::<Vec<_>>()
        .join("\n")
}

/// The pid of the granlift process running `task` for the sweep in `out`.
fn task_pid(out: &Path, task: &str) -> Option<i32> {
    for e in std::fs::read_dir("/proc").ok()?.flatten() {
        let Ok(pid) = e.file_name().to_string_lossy().parse::<i32>() else {
            continue;
        };
        let Ok(cmd) = std::fs::read(e.path().join("cmdline")) else {
            continue;
        };
        let args: Vec<String> = cmd
            .split(|b| *b == 0)
            .map(|a| String::from_utf8_lossy(a).to_string())
            .collect();
        let has = |x: &str| args.iter().any(|a| a == x);
        if has("--run-task") && has(task) && has(&out.to_string_lossy()) {
            return Some(pid);
        }
    }
    None
}

fn status(c: &Cluster, out: &Path) -> String {
    let o = c
        .granlift()
        .args(["sweep", SWEEP, "--status", "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "--status: {}", text(&o));
    String::from_utf8_lossy(&o.stdout).to_string()
}

fn state_of(status: &str, task: &str) -> String {
    status
        .lines()
        .find(|l| l.split_whitespace().next() == Some(task))
        .unwrap_or_else(|| panic!("no {task} in the status:\n{status}"))
        .to_string()
}

/// The first checkpoint step a log says its task resumed from.
fn resumed_from(log: &str) -> Option<u64> {
    log.lines()
        .find(|l| l.contains("from its checkpoint at step"))
        .and_then(|l| l.rsplit(' ').next())
        .and_then(|s| s.parse().ok())
}

#[test]
fn a_slurm_sweep_survives_cancel_requeue_and_kill_and_equals_the_local_sweep() {
    let _one = ONE_CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let c = Cluster::start("main");
    let t = c.dir.join("work");
    let (local, out, cache) = (t.join("local"), t.join("s/out"), t.join("s/cache"));
    // the reference: the local sweep, one case at a time
    let o = c
        .granlift()
        .args([
            "sweep",
            SWEEP,
            "--jobs",
            "1",
            "--threads",
            "1",
            "--quiet",
            "--out",
        ])
        .arg(local.join("out"))
        .arg("--cache")
        .arg(local.join("cache"))
        .output()
        .unwrap();
    assert!(o.status.success(), "local sweep: {}", text(&o));
    let submit = |extra: &[&str]| {
        c.granlift()
            .args(["sweep", SWEEP, "--slurm", "--threads", "1", "--out"])
            .arg(&out)
            .arg("--cache")
            .arg(&cache)
            .args(extra)
            .output()
            .unwrap()
    };
    let ledger = out.join("slurm/ledger.json");

    // no sbatch on PATH: a clear error, nothing recorded
    let empty = t.join("empty-path");
    std::fs::create_dir_all(&empty).unwrap();
    let o = c
        .granlift()
        .env("PATH", &empty)
        .args(["sweep", SWEEP, "--slurm", "--out"])
        .arg(&out)
        .arg("--cache")
        .arg(&cache)
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("sbatch is not on PATH"),
        "{}",
        text(&o)
    );
    assert!(!ledger.exists());

    // a partition the cluster does not have: sbatch's own message, nothing recorded
    let o = submit(&["--partition", "nosuchpartition"]);
    assert!(!o.status.success(), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr).to_lowercase();
    assert!(
        err.contains("sbatch refused job flow-0") && err.contains("invalid partition"),
        "{}",
        text(&o)
    );
    assert!(err.contains("nothing was submitted"), "{}", text(&o));
    assert!(!ledger.exists(), "a refused submission was recorded");

    // before anything ran
    let s = status(&c, &out);
    assert!(
        s.contains("total 5: 0 done, 0 running, 0 pending, 0 failed, 5 never run"),
        "{s}"
    );

    // round 1: flow, reference, an array of the three cases one at a time (so each stage
    // below finds its case running), collect
    let o = submit(&["--max-running", "1"]);
    assert!(o.status.success(), "--slurm: {}", text(&o));
    let first = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(first.contains("submitted 4 jobs"), "{first}");
    let started = |task: &str| log_of(&out, 1, task).contains("starting case");
    let own_id = |job: &str| {
        c.queue()
            .into_iter()
            .find(|(j, _, _)| j == job)
            .map(|(_, id, _)| id)
    };
    let array_of_cases = first
        .lines()
        .find(|l| l.contains(" cases-0 "))
        .and_then(|l| l.split_whitespace().next())
        .expect("the cases' array job id")
        .to_string();
    // 1. scancel case 0 while it runs: SIGTERM, a checkpoint, no requeue
    wait_for(&c, 180, "case:0 to start", || started("case:0"));
    std::thread::sleep(Duration::from_secs(3));
    let s = status(&c, &out);
    assert!(state_of(&s, "flow:0").contains("done"), "{s}");
    assert!(state_of(&s, "case:0").contains("running"), "{s}");
    c.run("scancel", &[&format!("{array_of_cases}_0")]);
    // 2. the early warning to case 1: it checkpoints and requeues itself with the same id
    wait_for(&c, 180, "case:1 to start", || started("case:1"));
    std::thread::sleep(Duration::from_secs(3));
    let job1 = format!("{array_of_cases}_1");
    c.run("scancel", &["--batch", "--signal=USR1", &job1]);
    wait_for(&c, 60, "case:1 to requeue itself", || {
        let show = c.run("scontrol", &["show", "job", &job1]);
        show.contains("Restarts=1") && show.contains("JobState=PENDING")
    });
    let s = status(&c, &out);
    assert!(state_of(&s, "case:1").contains("pending"), "{s}");
    let id1 = own_id(&job1).expect("the requeued task is in the queue");
    // a requeued job waits ~120 s before it may start again; the test does not
    c.run(
        "scontrol",
        &["update", &format!("JobId={id1}"), "StartTime=now"],
    );
    // 3. SIGKILL case 2's granlift (no signal handler runs, as under GraceTime 0)
    wait_for(&c, 180, "case:2 to start", || started("case:2"));
    std::thread::sleep(Duration::from_secs(3));
    let pid = task_pid(&out, "case:2").expect("case:2's granlift process");
    assert!(
        Command::new("kill")
            .args(["-KILL", &pid.to_string()])
            .status()
            .unwrap()
            .success()
    );
    wait_for(&c, 240, "round 1 to end (collect included)", || {
        c.queue().is_empty()
    });
    let log1 = log_of(&out, 1, "case:1");
    assert!(log1.contains("requeue 1 of at most"), "{log1}");
    assert!(log1.contains("(restart 1)"), "{log1}");
    assert!(resumed_from(&log1).is_some_and(|s| s > 12_000), "{log1}");
    let s = status(&c, &out);
    assert!(state_of(&s, "case:1").contains("done"), "{s}");
    for k in ["case:0", "case:2"] {
        assert!(state_of(&s, k).contains("failed"), "{s}");
    }
    assert!(
        s.contains("total 5: 3 done, 0 running, 0 pending, 2 failed, 0 never run"),
        "{s}"
    );
    let missing = std::fs::read_to_string(out.join("missing.txt")).unwrap();
    let listed: Vec<&str> = missing
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert_eq!(listed, ["case:0", "case:2"], "{missing}");

    // round 2: exactly the two unfinished cases (and a collect), resuming from checkpoints
    let o = submit(&[]);
    assert!(o.status.success(), "resubmission: {}", text(&o));
    let second = String::from_utf8_lossy(&o.stdout).to_string();
    let mut tasks: Vec<&str> = second
        .lines()
        .filter(|l| l.split_whitespace().nth(1).is_some_and(|n| n != "collect"))
        .filter(|l| !l.starts_with("submitted"))
        .flat_map(|l| l.split_whitespace().skip(2))
        .collect();
    tasks.sort();
    assert_eq!(tasks, ["case:0", "case:2"], "{second}");
    assert!(second.contains(" collect"), "{second}");
    wait_for(&c, 240, "round 2 to end", || c.queue().is_empty());
    for k in ["case:0", "case:2"] {
        let l = log_of(&out, 2, k);
        assert!(
            resumed_from(&l).is_some_and(|s| s > 12_000),
            "{k} did not resume from a checkpoint past its start (step 12000):\n{l}"
        );
    }
    let s = status(&c, &out);
    assert!(
        s.contains("total 5: 5 done, 0 running, 0 pending, 0 failed, 0 never run"),
        "{s}"
    );
    let a = std::fs::read_to_string(local.join("out/sweep.csv")).unwrap();
    let b = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(
        a, b,
        "sweep.csv through SLURM differs from the local --jobs 1 sweep"
    );
    assert_eq!(a.lines().filter(|l| !l.starts_with('#')).count(), 4, "{a}");

    // round 3: nothing left to submit, nothing submitted
    let before = std::fs::read_to_string(&ledger).unwrap();
    let o = submit(&[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("all 5 tasks are done"),
        "{}",
        text(&o)
    );
    assert_eq!(std::fs::read_to_string(&ledger).unwrap(), before);
    // the folder's own status (`granlift sweep DIR --status`) works from its ledger
    let o = c
        .granlift()
        .args(["sweep"])
        .arg(&out)
        .arg("--status")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("5 done"),
        "{}",
        text(&o)
    );
    // another sweep into this folder is refused, and records nothing
    let o = c
        .granlift()
        .args(["sweep", "scenes/tests/sweep_tiny.ron", "--slurm", "--out"])
        .arg(&out)
        .arg("--cache")
        .arg(&cache)
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("written by a different sweep"),
        "{}",
        text(&o)
    );
    assert_eq!(std::fs::read_to_string(&ledger).unwrap(), before);
    drop(c);
}

/// A case longer than its real time limit: SLURM's early warning (`--signal=B:USR1@45` with
/// `--time 00:02:00`) makes it checkpoint and requeue itself, as many times as it takes, and it
/// finishes. Minutes of wall time, so opt-in:
/// `cargo test --release --test slurm_cluster -- --ignored`.
#[test]
#[ignore = "minutes: a real time limit; run with -- --ignored"]
fn a_case_longer_than_its_time_limit_requeues_itself_and_finishes() {
    let _one = ONE_CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let c = Cluster::start("limit");
    let t = c.dir.join("work");
    std::fs::create_dir_all(&t).unwrap();
    // one case of 15 s of flow: ~2e9 particle-steps, several minutes on one core
    let sweep = t.join("long.ron");
    std::fs::write(
        &sweep,
        format!(
            "Sweep(name: \"long\", base: \"{}\", d_over_dp: [1.0], y0: [0.035], develop: 0.12, \
             equilibrate: 0.02, measure: 15.0, reference_measure: 0.05, probe_every: 200)",
            root().join("scenes/tests/slurm_base.ron").display()
        ),
    )
    .unwrap();
    let out = t.join("out");
    let o = c
        .granlift()
        .arg("sweep")
        .arg(&sweep)
        .args([
            "--slurm",
            "--threads",
            "1",
            "--time",
            "00:02:00",
            "--signal-lead",
            "45",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let t0 = Instant::now();
    while !c.queue().is_empty() {
        assert!(
            t0.elapsed() < Duration::from_secs(1500),
            "the sweep did not end; queue {:?}\n{}",
            c.queue(),
            c.logs()
        );
        // release each requeued task at once instead of after SLURM's ~120 s
        for (job, id, state) in c.queue() {
            if state == "PENDING" && job.contains('_') {
                let show = c.run("scontrol", &["show", "job", &id]);
                if show.contains("Reason=BeginTime") {
                    c.run(
                        "scontrol",
                        &["update", &format!("JobId={id}"), "StartTime=now"],
                    );
                }
            }
        }
        std::thread::sleep(Duration::from_secs(1));
    }
    let log = log_of(&out, 1, "case:0");
    assert!(log.contains("requeue 1 of at most"), "{log}");
    let o = c
        .granlift()
        .arg("sweep")
        .arg(&out)
        .arg("--status")
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("total 3: 3 done"), "{s}\n{log}");
    assert!(out.join("sweep.csv").exists());
    drop(c);
}
