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

#[test]
fn a_second_ctrl_c_exits_at_once() {
    let out = tmp("twice");
    let child = running(&out);
    let pid = child.id();
    signal(&format!("kill -INT {pid}; kill -INT {pid}"));
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    // the first Ctrl-C's orderly end prints the resume hint; the immediate exit does not
    assert!(
        !err.contains("resume with"),
        "the second Ctrl-C did not cut the run short: {err}"
    );
    // what is on disk is a complete checkpoint (written atomically): the run resumes from it
    resumes_to_the_end(&out);
    let _ = std::fs::remove_dir_all(out);
}
