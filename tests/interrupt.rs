//! Signals to a real `granlift run` process: SIGINT, SIGTERM and SIGUSR1 (SLURM's time-limit
//! warning) each stop the run with a checkpoint and the resume hint; a second signal while
//! the first is being handled exits at once (status 130, no hint: "Ctrl-C twice" means now),
//! and the checkpoint on disk is still a good one: the run resumes from it and finishes.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_granlift")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-int-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

/// `granlift run scenes/tests/resume.ron` into `out`, once its first periodic checkpoint
/// (the scene writes one every 0.3 s of wall time) is there.
fn running(out: &Path) -> Child {
    let child = Command::new(bin())
        .current_dir(root())
        .args(["run", "scenes/tests/resume.ron", "--threads", "1", "--out"])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    // the start-state checkpoint and thermo.csv exist once the stepping has begun
    while !(out.join("checkpoint.bin").exists() && out.join("thermo.csv").exists()) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the run never started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(500));
    child
}

fn signal(pids_and_signals: &str) {
    // one shell, its builtin `kill` for each: the signals arrive microseconds apart
    let s = Command::new("sh")
        .arg("-c")
        .arg(pids_and_signals)
        .status()
        .unwrap();
    assert!(s.success(), "{pids_and_signals}");
}

fn resumes_to_the_end(out: &Path) {
    let o = Command::new(bin())
        .current_dir(root())
        .args([
            "run",
            "scenes/tests/resume.ron",
            "--threads",
            "1",
            "--quiet",
            "--resume",
            "--out",
        ])
        .arg(out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "resume after the signal: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn term_and_usr1_checkpoint_like_ctrl_c() {
    for sig in ["TERM", "USR1"] {
        let out = tmp(sig);
        let child = running(&out);
        signal(&format!("kill -{sig} {}", child.id()));
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(130), "SIG{sig}: {err}");
        assert!(err.contains("checkpoint written"), "SIG{sig}: {err}");
        resumes_to_the_end(&out);
        let _ = std::fs::remove_dir_all(out);
    }
}

/// Whether SIGINT is still pending (not yet delivered) for process `pid`: standard signals do
/// not queue, so a second `kill -INT` sent while the first is pending merges with it.
fn sigint_pending(pid: u32) -> Option<bool> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let mask = |key: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(key))
            .and_then(|v| u64::from_str_radix(v.trim(), 16).ok())
            .unwrap_or(0)
    };
    // SIGINT = 2: bit 1 of the pending masks (thread and process)
    Some((mask("SigPnd:") | mask("ShdPnd:")) & 0b10 != 0)
}

#[test]
fn a_second_ctrl_c_exits_at_once() {
    // The second SIGINT is sent as soon as the first has been delivered (it no longer shows
    // as pending in /proc), while the run writes its checkpoint. On a small scene that write
    // can be over before the second signal lands, in which case the run ends in order: such
    // an attempt proves nothing and is repeated (at most 10 times); an immediate exit must be
    // seen in one of them.
    let mut orderly = vec![];
    for attempt in 0..10 {
        let out = tmp(&format!("twice{attempt}"));
        let child = running(&out);
        let pid = child.id();
        signal(&format!("kill -INT {pid}"));
        let t0 = Instant::now();
        while sigint_pending(pid) == Some(true) && t0.elapsed() < Duration::from_secs(10) {
            std::hint::spin_loop();
        }
        // a process already gone ends with its orderly status below
        let _ = Command::new("kill")
            .args(["-INT", &pid.to_string()])
            .status();
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(130), "{err}");
        // what is on disk is a complete checkpoint (written atomically): the run resumes
        // from it either way
        resumes_to_the_end(&out);
        let _ = std::fs::remove_dir_all(&out);
        // the first Ctrl-C's orderly end prints the resume hint; the immediate exit does not
        if !err.contains("resume with") {
            return;
        }
        orderly.push(err);
    }
    panic!(
        "in 10 attempts the second Ctrl-C never cut the run short: {:?}",
        orderly.last()
    );
}
