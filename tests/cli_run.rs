//! The `run` command end to end: the quick scene's smoke run, its profile snapshot and its
//! figures (`plot`), determinism (same seed → bit-identical thermo.csv; 1 and 2 threads alike).

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_granlift")
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn run(scene: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = Command::new(bin())
        .current_dir(root)
        .args(["run", scene, "--quiet", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("granlift runs");
    assert!(
        o.status.success(),
        "run failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// The quick scene (2,000 particles, 0.6 s): finite energies, no particle lost, overlaps
/// bounded (0.05 d: the settling impacts are below 1.5 m/s, whose Hertz overlap is 0.03 d),
/// and a snapshot of its time-averaged profiles.
#[test]
fn quick_scene_smoke_run_and_profile_snapshot() {
    let out = tmp("quick");
    run("scenes/quick.ron", &out, &["--threads", "1"]);
    let s = summary(&out);
    assert_eq!(s["mobile_particles"], 2000);
    assert_eq!(s["steps"], 60000);
    let ke = s["kinetic_energy_j"].as_f64().unwrap();
    assert!(ke.is_finite() && ke > 0.0);
    let ov = s["max_overlap_over_d"].as_f64().unwrap();
    assert!(ov > 0.0 && ov < 0.05, "max overlap {ov}");
    let phi = s["phi_bulk"].as_f64().unwrap();
    assert!((0.5..0.65).contains(&phi), "bulk φ {phi}");
    for f in [
        "scene.ron",
        "thermo.csv",
        "profiles.csv",
        "summary.json",
        "checkpoint.bin",
    ] {
        assert!(out.join(f).exists(), "{f} written");
    }
    // snapshot of the slab and CG profiles: φ to 3 decimals, u_x to 1 mm/s, stresses to 1 Pa,
    // T to 3 significant digits (the meaningful digits of a 0.2 s average over 2,000 particles)
    let text = std::fs::read_to_string(out.join("profiles.csv")).unwrap();
    let mut rows =
        String::from("   y_m    phi   ux_m_s  W_pa   P_pa  syy_pa  sxy_pa     T_J  cg_phi\n");
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().unwrap_or(f64::NAN))
            .collect();
        if v[1] < 0.005 {
            continue;
        }
        rows += &format!(
            "{:7.4} {:6.3} {:7.3} {:6.0} {:6.0} {:6.0} {:6.0} {:9.2e} {:6.3}\n",
            v[0], v[1], v[2], v[3], v[4], v[6], v[8], v[9], v[10]
        );
    }
    let s = summary(&out);
    assert!(s["I_theta"].as_f64().is_some(), "Bagnold fit reported");
    assert!(
        s["point_probe"][0]["mean_p_pa"].as_f64().unwrap() > 0.0,
        "reference point probe"
    );
    for f in ["probe.csv", "probe_histogram.csv"] {
        assert!(out.join(f).exists(), "{f} written");
    }
    insta::with_settings!({snapshot_path => "../snapshots", prepend_module_to_snapshot => false}, {
        insta::assert_snapshot!("quick_profiles", rows);
    });
    // `plot` draws the run's figures (Fig. 5 from the profiles, Fig. 11 from the probe) and
    // names them; a folder without outputs is an error that says what is missing
    let o = Command::new(bin())
        .args(["plot"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let listed = String::from_utf8_lossy(&o.stdout).to_string();
    for f in ["fig5a_pressure.svg", "fig11_pressure_histogram"] {
        assert!(listed.contains(f), "{f} in {listed}");
    }
    for line in listed.lines() {
        let svg = std::fs::read_to_string(line).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("</svg>"),
            "{line} is an SVG"
        );
    }
    let empty = tmp("plot-empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = Command::new(bin())
        .args(["plot"])
        .arg(&empty)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nothing to plot"));
    let _ = std::fs::remove_dir_all(&empty);
    let _ = std::fs::remove_dir_all(&out);
}

/// Same scene and seed: bit-identical thermo.csv, and the same with 2 threads.
#[test]
fn same_seed_gives_identical_thermo_for_any_thread_count() {
    let (a, b, c) = (tmp("det-a"), tmp("det-b"), tmp("det-c"));
    let args = ["--duration", "0.1"];
    run(
        "scenes/quick.ron",
        &a,
        &[&args[..], &["--threads", "1"]].concat(),
    );
    run(
        "scenes/quick.ron",
        &b,
        &[&args[..], &["--threads", "1"]].concat(),
    );
    run(
        "scenes/quick.ron",
        &c,
        &[&args[..], &["--threads", "2"]].concat(),
    );
    let ta = std::fs::read(a.join("thermo.csv")).unwrap();
    assert_eq!(
        ta,
        std::fs::read(b.join("thermo.csv")).unwrap(),
        "two runs, same seed"
    );
    assert_eq!(
        ta,
        std::fs::read(c.join("thermo.csv")).unwrap(),
        "1 vs 2 threads"
    );
    for d in [a, b, c] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// More threads than cores: the run does what was asked, warns that it will be slower, and
/// its results are those of one thread.
#[test]
fn more_threads_than_cores_warns_and_gives_the_same_results() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (a, b) = (tmp("over-a"), tmp("over-b"));
    let args = ["--duration", "0.02"];
    run(
        "scenes/quick.ron",
        &a,
        &[&args[..], &["--threads", "1"]].concat(),
    );
    let many = (cores + 1).to_string();
    let o = run(
        "scenes/quick.ron",
        &b,
        &[&args[..], &["--threads", many.as_str()]].concat(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!("warning: {many} threads on {cores} cores")),
        "warning missing: {err}"
    );
    assert_eq!(
        std::fs::read(a.join("thermo.csv")).unwrap(),
        std::fs::read(b.join("thermo.csv")).unwrap()
    );
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}
