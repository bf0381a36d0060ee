//! Sweeps: an interrupted and resumed sweep gives the same sweep.csv as an uninterrupted one;
//! a folder holding another scene's run is an error, not reused; a snapshot of the quick
//! sweep's table.

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_granlift")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn sweep(file: &str, out: &Path, cache: &Path) -> std::process::Output {
    Command::new(bin())
        .current_dir(root())
        .args([
            "sweep",
            file,
            "--jobs",
            "2",
            "--threads",
            "1",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
            "--cache",
            cache.to_str().unwrap(),
        ])
        .output()
        .unwrap()
}

#[test]
fn an_interrupted_sweep_resumes_to_the_same_table() {
    let (a, b) = (tmp("a"), tmp("b"));
    let o = sweep(
        "scenes/tests/sweep_tiny.ron",
        &a.join("out"),
        &a.join("cache"),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // start the same sweep elsewhere and kill the whole process group once cases are running
    let child = Command::new(bin())
        .current_dir(root())
        .args([
            "sweep",
            "scenes/tests/sweep_tiny.ron",
            "--jobs",
            "2",
            "--threads",
            "1",
            "--quiet",
        ])
        .arg("--out")
        .arg(b.join("out"))
        .arg("--cache")
        .arg(b.join("cache"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .process_group(0)
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let started = |d: &Path| {
        std::fs::read_dir(d)
            .map(|rd| {
                rd.flatten().any(|e| {
                    e.file_name().to_string_lossy().starts_with("case_")
                        && e.path().join("checkpoint.bin").exists()
                })
            })
            .unwrap_or(false)
    };
    while !started(&b.join("out")) {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "cases never started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    let pgid = child.id().to_string();
    let _ = Command::new("kill")
        .args(["-KILL", "--", &format!("-{pgid}")])
        .status();
    let mut child = child;
    let _ = child.wait();
    assert!(!b.join("out/sweep.csv").exists(), "killed before the end");
    let o = sweep(
        "scenes/tests/sweep_tiny.ron",
        &b.join("out"),
        &b.join("cache"),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ta = std::fs::read_to_string(a.join("out/sweep.csv")).unwrap();
    let tb = std::fs::read_to_string(b.join("out/sweep.csv")).unwrap();
    assert_eq!(ta, tb, "resumed sweep table");
    assert_eq!(
        ta.lines().filter(|l| !l.starts_with('#')).count(),
        3,
        "header and two cases"
    );
    // `--collect` rebuilds the table from the finished cases and runs nothing; with one
    // case's summary gone that case is listed in missing.txt instead
    std::fs::remove_file(a.join("out/sweep.csv")).unwrap();
    // `granlift sweep sweep_tiny.ron ARGS --out DIR/out --cache DIR/cache`
    let tiny = |dir: &Path, args: &[&str]| {
        Command::new(bin())
            .current_dir(root())
            .args(["sweep", "scenes/tests/sweep_tiny.ron"])
            .args(args)
            .arg("--out")
            .arg(dir.join("out"))
            .arg("--cache")
            .arg(dir.join("cache"))
            .output()
            .unwrap()
    };
    let collect = |dir: &Path| tiny(dir, &["--collect", "--threads", "1"]);
    let o = collect(&a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let data = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| !l.starts_with('#'))
            .map(String::from)
            .collect()
    };
    let tc = std::fs::read_to_string(a.join("out/sweep.csv")).unwrap();
    assert_eq!(data(&tc), data(&ta), "collected table");
    let case = std::fs::read_dir(a.join("out"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("case_")
        })
        .unwrap();
    std::fs::rename(case.join("summary.json"), case.join("summary.json.away")).unwrap();
    let o = collect(&a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let missing = std::fs::read_to_string(a.join("out/missing.txt")).unwrap();
    assert!(
        missing.contains(&*case.file_name().unwrap().to_string_lossy())
            && missing.contains("not finished"),
        "{missing}"
    );
    assert_eq!(
        data(&std::fs::read_to_string(a.join("out/sweep.csv")).unwrap()).len(),
        2,
        "header and the one finished case"
    );
    assert!(
        !case.join("summary.json").exists(),
        "nothing was run (a rerun would have written its summary)"
    );
    // the same folder under a sweep that changed what its reference run computes (a third size
    // adds that size's probe channel to it): an error naming the folder, nothing reused, run
    // or overwritten
    let reference = std::fs::read_dir(a.join("out"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.file_name().unwrap().to_string_lossy().starts_with("ref_"))
        .unwrap();
    let files = |d: &Path| {
        ["input.ron", "summary.json", "done.json", "scene.ron"]
            .map(|f| std::fs::read(d.join(f)).unwrap_or_default())
    };
    let before = files(&reference);
    let o = tiny(
        &a,
        &[
            "--set",
            "sweep.d_over_dp=[1.0, 2.0, 3.0]",
            "--jobs",
            "1",
            "--threads",
            "1",
            "--quiet",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains("holds a finished run of a different scene")
            && err.contains(&*reference.file_name().unwrap().to_string_lossy()),
        "{err}"
    );
    assert!(
        before == files(&reference),
        "the reference folder is untouched"
    );
    assert!(
        !std::fs::read_dir(a.join("out")).unwrap().any(|e| e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with("case_d3")),
        "no case of the new size was started"
    );
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// The quick sweep end to end (about 2 minutes on 2 cores): the table, rounded to the digits
/// its statistics support (the lift to 0.01, ΔP/P0 and ΔT/T0 to 0.001, φ to 0.001), and its
/// figures.
#[test]
fn quick_sweep_table_snapshot() {
    let d = tmp("quick");
    let o = sweep("scenes/sweeps/quick.ron", &d.join("out"), &d.join("cache"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(d.join("out/sweep.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let mut rows = String::from("d_over_dp lift lift_se dP/P0 dT/T0 eq32 jing phi phi_I\n");
    for l in lines {
        let v: Vec<&str> = l.split(',').collect();
        let f = |n: &str| v[col(n)].parse::<f64>().unwrap_or(f64::NAN);
        rows += &format!(
            "{} {:.2} {:.2} {:.3} {:.3} {:.3} {:.3} {:.3} {:.3}\n",
            v[col("d_over_dp")],
            f("lift"),
            f("lift_se"),
            f("dp_over_p0"),
            f("dt_over_t0"),
            f("eq32_33"),
            f("jing"),
            f("phi"),
            f("phi_i")
        );
    }
    insta::with_settings!({snapshot_path => "../snapshots", prepend_module_to_snapshot => false}, {
        insta::assert_snapshot!("quick_sweep_table", rows);
    });
    // the model inputs carry SEs (the reference run's block series) and the models theirs by
    // propagation: Jing and Archimedes are linear in φ, so their SEs are φ's scaled
    for l in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let v: Vec<&str> = l.split(',').collect();
        let f = |n: &str| v[col(n)].parse::<f64>().unwrap_or(f64::NAN);
        for n in ["phi_se", "i_theta_se", "mu_bulk_se", "p0_hydrostatic_pa_se"] {
            assert!(f(n) > 0.0 && f(n).is_finite(), "{n} = {}", v[col(n)]);
        }
        assert!(f("phi_avg_s") > 0.9, "phi_avg_s {}", f("phi_avg_s"));
        let rel = |a: f64, b: f64| (a - b).abs() <= 1e-5 * b.abs();
        assert!(rel(f("jing_se"), f("jing") / f("phi") * f("phi_se")));
        assert!(rel(
            f("archimedes_se"),
            f("archimedes") / f("phi") * f("phi_se")
        ));
        // P0 hydrostatic = ρ_p φ g_y (h_c − y0): within the same-run bound of its inputs
        assert!(f("p0_hydrostatic_pa_se") >= f("p0_hydrostatic_pa") * f("phi_se") / f("phi"));
    }
    // the run's φ_I series ends at the final state, whose φ_I `lift` also computes (the
    // quick windows hold fewer than 32 samples, so the table's φ_I is the final state's)
    for e in std::fs::read_dir(d.join("out")).unwrap() {
        let p = e.unwrap().path();
        if !p
            .file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("case_")
        {
            continue;
        }
        let series = std::fs::read_to_string(p.join("phi_i.csv")).unwrap();
        let last: f64 = series
            .lines()
            .last()
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        let name = p
            .file_name()
            .unwrap()
            .to_string_lossy()
            .replacen("case_", "lift_", 1);
        let v: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(d.join("out").join(format!("{name}.json"))).unwrap(),
        )
        .unwrap();
        let final_state = v["phi_i"].as_f64().unwrap();
        assert!(
            (last - final_state).abs() < 1e-8,
            "{name}: {last} vs {final_state}"
        );
    }
    // ΔP/P0 and ΔT/T0 of the table are those of the chosen reading (P0, T0 centred on bed
    // particles), the same numbers `lift` reports under `delta_p`
    let mut cases = 0;
    for e in std::fs::read_dir(d.join("out")).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if !(name.starts_with("lift_") && name.ends_with(".json")) {
            continue;
        }
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        assert_eq!(v["p0_basis"], "centred on bed particles", "{name}");
        for (k, c) in [("dp_over_p0", "dp_over_p0"), ("dt_over_t0", "dt_over_t0")] {
            let a = v[k].as_f64().unwrap();
            let b = v["delta_p"][c]["value"].as_f64().unwrap();
            // the same P1 and P0, summed from files written with different digits
            assert!(
                (a - b).abs() <= 1e-5 * b.abs().max(1e-3),
                "{name} {k}: {a} vs {b}"
            );
            let (sa, sb) = (
                v[format!("{k}_avg")]["se"].as_f64().unwrap(),
                v["delta_p"][c]["se"].as_f64().unwrap(),
            );
            // both propagate the same two runs' SEs (different routes): within a factor 1.5
            assert!(
                sa / sb > 0.67 && sa / sb < 1.5,
                "{name} {k} SE: {sa} vs {sb}"
            );
        }
        cases += 1;
    }
    assert!(cases >= 2, "{cases} lift files");
    for f in [
        "fig7_lift_vs_size.svg",
        "fig9_dP_dT.svg",
        "fig6_fs_vs_fbn.svg",
    ] {
        assert!(d.join("out").join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(d);
}
