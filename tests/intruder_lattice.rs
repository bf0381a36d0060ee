//! The intruder lattice (`intruder.lattice: IntruderLattice(nx, nz)`): real runs of
//! `scenes/tests/resume.ron` (1500 particles in a 10 d_p box, d_I = 2 d_p) with 2 × 2
//! intruders, fresh and inserted into a developed state, and the refusal of a lattice whose
//! neighbours would start closer than 2 d_p.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_granlift")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-lattice-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn granlift(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(bin())
        .current_dir(root())
        .args(args)
        .output()
        .expect("granlift starts");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

const LATTICE: &str = "intruder.lattice=IntruderLattice(nx: 2, nz: 2)";

/// The data rows of a CSV as numbers, with its column names.
fn table(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_lattice_run_records_the_mean_series_every_intruder_and_their_gap() {
    let out = tmp("fresh");
    let o = out.to_str().unwrap();
    let (code, _, err) = granlift(&[
        "run",
        "scenes/tests/resume.ron",
        "--set",
        LATTICE,
        "--set",
        "time.duration=0.15",
        "--out",
        o,
        "--quiet",
        "--threads",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    let (head, rows) = table(&out.join("tether.csv"));
    let col = |n: &str| head.iter().position(|c| c == n).unwrap();
    let (f, g) = (col("spring_force_n"), col("min_gap_m"));
    let fk: Vec<usize> = (1..=4)
        .map(|k| col(&format!("spring_force_n_{k}")))
        .collect();
    assert_eq!(head.len(), 4 + 8, "{head:?}");
    assert!(rows.len() > 100);
    for r in &rows {
        // the series the lift comes from is the per-sample mean over the intruders (to the
        // written digits: each value round-trips, the mean of the rounded ones differs in the
        // last place at most)
        let mean = fk.iter().map(|&k| r[k]).sum::<f64>() / 4.0;
        assert!(
            (r[f] - mean).abs() <= 1e-12 * r[f].abs().max(1e-9),
            "{} vs {mean}",
            r[f]
        );
    }
    // the lattice starts with a surface gap of l/2 − d_I = 0.025 − 0.01 m, and the intruders
    // drift apart or together from there
    assert!((rows[0][g] - 0.015).abs() < 1e-4, "{}", rows[0][g]);
    let min_gap = rows.iter().map(|r| r[g]).fold(f64::INFINITY, f64::min);
    let s = summary(&out);
    assert_eq!(s["particles"], 1500, "the bed, without the intruders");
    assert_eq!(s["mobile_particles"], 1504);
    let (code, json, err) = granlift(&["lift", o, "--json"]);
    assert_eq!(code, 0, "{err}");
    let l: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(l["lattice"], serde_json::json!([2, 2]));
    let g_dp = l["min_gap_over_dp"].as_f64().unwrap();
    assert!(
        (g_dp - min_gap / 0.005).abs() < 1e-9,
        "{g_dp} vs {}",
        min_gap / 0.005
    );
    assert_eq!(l["gap_valid"], serde_json::json!(min_gap >= 0.01));
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn a_lattice_is_inserted_into_a_developed_flow_and_one_by_one_is_the_single_intruder() {
    let flow = tmp("flow");
    let (code, _, err) = granlift(&[
        "run",
        "scenes/tests/resume.ron",
        "--set",
        "intruder=None",
        "--set",
        "time.duration=0.12",
        "--out",
        flow.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    let run = |name: &str, set: &str| -> PathBuf {
        let out = tmp(name);
        let (code, _, err) = granlift(&[
            "run",
            "scenes/tests/resume.ron",
            "--set",
            set,
            "--set",
            "time.duration=0.13",
            "--from",
            flow.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--threads",
            "1",
        ]);
        assert_eq!(code, 0, "{err}");
        out
    };
    let lat = run("insert", LATTICE);
    let s = summary(&lat);
    assert_eq!(
        s["particles"], 1500,
        "the bed keeps its count (overlapped ones moved up)"
    );
    assert_eq!(s["mobile_particles"], 1504);
    let (head, rows) = table(&lat.join("tether.csv"));
    // every intruder starts at y0 = 0.04 m (the first row is 20 steps in)
    for k in 1..=4 {
        let c = head.iter().position(|c| *c == format!("y_m_{k}")).unwrap();
        assert!(
            (rows[0][c] - 0.04).abs() < 2e-4,
            "intruder {k}: {}",
            rows[0][c]
        );
    }
    // a 1 × 1 lattice is the single intruder, bit for bit
    let one = run("one", "intruder.lattice=IntruderLattice(nx: 1, nz: 1)");
    let single = run("single", "time.duration=0.13");
    let data = |d: &Path| {
        std::fs::read_to_string(d.join("tether.csv"))
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    assert_eq!(data(&one), data(&single));
    for d in [flow, lat, one, single] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_lattice_too_dense_for_the_box_is_refused() {
    let (code, _, err) = granlift(&[
        "check",
        "scenes/tests/resume.ron",
        "--set",
        "intruder.lattice=IntruderLattice(nx: 3, nz: 1)",
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("leave a surface gap of 0.0067 m, under 2 d_p") && err.contains("use nx ≤ 2"),
        "{err}"
    );
    let (code, _, err) = granlift(&[
        "check",
        "scenes/tests/resume.ron",
        "--set",
        "intruder.lattice=IntruderLattice(nx: 0, nz: 1)",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("1 to 16 intruders along each axis"), "{err}");
}
