//! The examples run on real outputs: `examples/quick_profile.rs` (a scene built in code, run
//! through the library, its profiles printed) and `examples/plot_results.py` on that run's
//! `profiles.csv` and on the `sweep.csv` of a real tiny sweep (scenes/tests/sweep_tiny.ron).
//! Headless: without matplotlib the script prints its tables, with it it also writes PNGs.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-ex-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn ok(o: &std::process::Output, what: &str) -> String {
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success(),
        "{what} failed: {out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

#[test]
fn the_examples_run_on_real_outputs() {
    let dir = tmp("all");
    let run = dir.join("run");
    // the Rust example, built and run by cargo as a user would (a no-op build when
    // `cargo test` has built the examples already)
    let o = Command::new(env!("CARGO"))
        .current_dir(root())
        .args([
            "run",
            "--release",
            "--quiet",
            "--example",
            "quick_profile",
            "--",
        ])
        .args(["--duration", "0.05", "--out", run.to_str().unwrap()])
        .output()
        .expect("cargo runs");
    let text = ok(&o, "cargo run --example quick_profile");
    assert!(
        text.contains("quick_profile: 1000 particles, 5000 steps"),
        "{text}"
    );
    assert!(text.contains("y [m]") && text.contains("P [Pa]"), "{text}");
    let table_rows = text
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<f64>().is_ok())
        })
        .count();
    assert!(table_rows >= 5, "profile rows: {text}");
    // a real tiny sweep
    let sw = dir.join("sweep");
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(root())
        .args(["sweep", "scenes/tests/sweep_tiny.ron", "--jobs", "2"])
        .args(["--threads", "1", "--quiet", "--out", sw.to_str().unwrap()])
        .args(["--cache", dir.join("cache").to_str().unwrap()])
        .output()
        .unwrap();
    ok(&o, "granlift sweep");
    let figs = dir.join("figs");
    let o = Command::new("python3")
        .current_dir(root())
        .arg("examples/plot_results.py")
        .args(["--sweep", sw.join("sweep.csv").to_str().unwrap()])
        .args(["--profiles", run.join("profiles.csv").to_str().unwrap()])
        .args(["--out", figs.to_str().unwrap()])
        .output()
        .expect("python3 runs");
    let text = ok(&o, "plot_results.py");
    assert!(
        text.contains("Fig. 5 (profiles)") && text.contains("Fig. 7 (lift"),
        "{text}"
    );
    // the lift of each case (one seed: the mean is the case's value) as sweep.csv has it
    let csv = std::fs::read_to_string(sw.join("sweep.csv")).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let mut cases = 0;
    for l in lines {
        let v: Vec<&str> = l.split(',').collect();
        let (d, lift): (f64, f64) = (
            v[col("d_over_dp")].parse().unwrap(),
            v[col("lift")].parse().unwrap(),
        );
        let want = format!("{d:>8} {lift:>9.3}");
        assert!(text.contains(&want), "`{want}` in {text}");
        cases += 1;
    }
    assert_eq!(cases, 2);
    if text.contains("matplotlib is not installed") {
        assert!(!figs.exists(), "text only");
    } else {
        for f in ["fig5_profiles.png", "fig7_lift_vs_size.png"] {
            assert!(figs.join(f).exists(), "{f}: {text}");
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}
