//! `granlift report speed-error` end to end on a tiny chute with very short averages: the
//! report has every setting, and its restitution column (deterministic, a binary collision)
//! behaves as the step size says: against the exact e = 0.880034
//! (`tests/reference/contact_reference.json`), the mean error over 16 phases at dt = 1e-5 s
//! (t_c/dt = 31) is below 2e-3 (the worst single phase of that dt measures 1.6e-3, a contact
//! detected up to one step late), and at dt = 5e-5 s (t_c/dt = 6) it is more than twice that
//! (measured 7 ×).

use std::path::Path;
use std::process::Command;

/// The report on `scene` with very short averages and one lift size, into `dir`.
fn report(root: &Path, scene: &Path, dir: &Path, quiet: bool) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(root)
        .args(["report", "speed-error"])
        .args(quiet.then_some("--quiet"))
        .args([
            "--average",
            "0.01",
            "--lift-average",
            "0.02",
            "--lift-sizes",
            "8",
            "--scene",
        ])
        .arg(scene)
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap()
}

#[test]
fn speed_error_report_has_every_setting_and_restitution_error_grows_with_dt() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("granlift-test-{}-se", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(root.join("scenes/tests/tiny_base.ron"))
        .unwrap()
        .replace(
            "duration: 1.0, settle: Settle(duration: 0.05)",
            "duration: 0.06, settle: Settle(duration: 0.05)",
        );
    assert!(base.contains("duration: 0.06"));
    let scene = dir.join("base.ron");
    std::fs::write(&scene, base).unwrap();
    let o = report(root, &scene, &dir, true);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("speed-vs-error.svg").exists());
    let md = std::fs::read_to_string(dir.join("speed-vs-error.md")).unwrap();
    let rows: Vec<Vec<String>> = md
        .lines()
        .filter(|l| l.starts_with("| dt "))
        .map(|l| l.split('|').map(|c| c.trim().to_string()).collect())
        .collect();
    assert_eq!(rows.len(), 10, "{md}");
    // columns: "", setting, psps, speed, wall, mean |Δe|, max |Δe|, ...
    let e = |label: &str| -> f64 {
        let r = rows
            .iter()
            .find(|r| r[1] == label)
            .unwrap_or_else(|| panic!("{label}"));
        r[5].parse()
            .unwrap_or_else(|_| panic!("{}: {}", label, r[5]))
    };
    // every setting was timed (the interleaved rounds after the physics): a positive rate,
    // and the speed column is that rate × dt / 1e-5 s
    for r in &rows {
        let psps: f64 = r[2]
            .parse()
            .unwrap_or_else(|_| panic!("{}: {}", r[1], r[2]));
        let speed: f64 = r[3].parse().unwrap();
        let dt: f64 = r[1]["dt ".len()..]
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(psps > 1e3 && psps.is_finite(), "{}: {psps}", r[1]);
        assert!(
            (speed / (psps * dt / 1e-5) - 1.0).abs() < 2e-3,
            "{}: {speed} vs {psps}",
            r[1]
        );
    }
    assert!(md.contains("median of 3 timed runs"), "{md}");
    // the report runs on one thread and says so (its speed column is per core)
    assert!(md.contains("on this machine, 1 thread(s)"), "{md}");
    assert!(md.contains("threads 1"), "{md}");
    // the lift column and its error against the first row, with the combined SE and z
    assert!(
        md.contains("| lift d=8 ± SE (T/τ) | Δlift d=8 ± SE (z) |"),
        "{md}"
    );
    let lift = |c: &str| -> (f64, f64) {
        let (m, rest) = c.split_once(" ± ").unwrap();
        let se = rest.split(' ').next().unwrap();
        (m.parse().unwrap(), se.parse().unwrap())
    };
    let (l0, s0) = lift(&rows[0][13]);
    assert_eq!(rows[0][14], "(reference)");
    for r in &rows[1..] {
        let (l, s) = lift(&r[13]);
        let (d, c) = lift(&r[14]);
        // the printed figures are rounded to 3 decimals
        assert!((d - (l - l0)).abs() < 2e-3, "{}: {d} vs {l} - {l0}", r[1]);
        assert!((c - s.hypot(s0)).abs() < 2e-3, "{}: {c}", r[1]);
        assert!(s > 0.0 && s.is_finite());
    }
    let fine = e("dt 1e-5 s, velocity Verlet, skin 2 mm");
    let coarse = e("dt 5e-5 s, velocity Verlet, skin 2 mm");
    assert!(fine < 2e-3, "restitution error at dt = 1e-5 s: {fine}");
    assert!(
        coarse > 2.0 * fine,
        "error at 5e-5 s {coarse} vs 1e-5 s {fine}"
    );
    // a second report of the same scene, plan and binary takes each setting's physics from
    // the progress file (as an interrupted one resumes) and re-times only: the same figures
    assert!(dir.join("speed-error-progress.ron").exists());
    let again = report(root, &scene, &dir, false);
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(again.status.success(), "{err}");
    assert_eq!(err.matches("(measured before").count(), 10, "{err}");
    let md2 = std::fs::read_to_string(dir.join("speed-vs-error.md")).unwrap();
    let physics = |md: &str| -> Vec<String> {
        md.lines()
            .filter(|l| l.starts_with("| dt "))
            .map(|l| {
                let c: Vec<&str> = l.split('|').collect();
                [&c[1..2], &c[5..]].concat().join("|")
            })
            .collect()
    };
    assert_eq!(physics(&md), physics(&md2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bad input to the report: a lift size that does not fit the box, a non-positive average.
#[test]
fn speed_error_report_refuses_bad_settings() {
    for args in [
        ["--lift-sizes", "12"],
        ["--lift-average", "0"],
        ["--average", "nan"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
            .args([
                "report",
                "speed-error",
                "--quiet",
                "--out",
                "/nonexistent-dir",
            ])
            .args(args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("allowed") || err.contains("must be in"),
            "{err}"
        );
    }
}
