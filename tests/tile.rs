//! `bench --tile-from`: a developed periodic flow replicated over a wider box is the same
//! flow. Every copy of a particle sees the same neighbourhood (its images), so the copies move
//! together; they drift apart only by roundoff (positions carry a different offset), which a
//! dense flow amplifies by about e per contact time; over 200 steps (≈ 2 t_c) that stays
//! below 1e-9 m.

mod common;
use common::*;
use std::path::Path;
use std::process::Command;

/// The source of the tiling: the quick scene run for 0.32 s into `out`.
fn develop_source(root: &Path, out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(root)
        .args([
            "run",
            "scenes/quick.ron",
            "--quiet",
            "--duration",
            "0.32",
            "--out",
        ])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_tiled_flow_moves_like_its_source_tile() {
    let dir = std::env::temp_dir().join(format!("granlift-test-{}-tile", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    develop_source(root, &dir);
    let text = std::fs::read_to_string(root.join("scenes/quick.ron"))
        .unwrap()
        .replace("Domain(lx: 0.05, lz: 0.05)", "Domain(lx: 0.1, lz: 0.15)");
    let big = scene(&text);
    let tiled = granlift::app::tile::tiled_scene(&big, &dir).unwrap();
    let n = 2000;
    assert_eq!(tiled.particles.len(), 6 * n, "2 x 3 tiles");
    assert!(tiled.bed.is_none() && tiled.base.is_none() && tiled.time.settle.is_none());
    // a box that is not a multiple of the source's is refused
    let odd = scene(&text.replace("lx: 0.1,", "lx: 0.12,"));
    let e = granlift::app::tile::tiled_scene(&odd, &dir).unwrap_err();
    assert!(e.contains("integer multiple"), "{e}");

    let mut sim = granlift::sim::Sim::new(tiled).unwrap();
    let mut contacts = 0;
    for _ in 0..200 {
        sim.step(true);
        contacts = sim.forces.contacts();
    }
    assert!(
        contacts as usize > 6 * n / 2,
        "a dense bed: {contacts} contacts"
    );
    let (lx, lz) = (0.05, 0.05);
    let mut worst: f64 = 0.0;
    for a in 0..n as u32 {
        let (x0, v0, _) = body(&sim, a);
        // tile (i = 1, k = 2) is block 1 * 3 + 2 = 5
        let (x5, v5, _) = body(&sim, 5 * n as u32 + a);
        let mut d = x5 - x0 - glam::DVec3::new(lx, 0.0, 2.0 * lz);
        d.x -= (d.x / (2.0 * lx)).round() * 2.0 * lx;
        d.z -= (d.z / (3.0 * lz)).round() * 3.0 * lz;
        worst = worst.max(d.length()).max((v5 - v0).length() * 1e-3);
    }
    assert!(worst < 1e-9, "copies drifted apart by {worst:e} m");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `run --tile-from`: a wide scene runs from the tiled state (all the copies, time from 0, no
/// settling), and resumes with the same option (the tiled scene is rebuilt identically, so
/// the checkpoint's scene hash matches).
#[test]
fn run_tile_from_runs_and_resumes_the_tiled_state() {
    let dir = std::env::temp_dir().join(format!("granlift-test-{}-tilerun", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bin = env!("CARGO_BIN_EXE_granlift");
    let src = dir.join("src");
    develop_source(root, &src);
    let text = std::fs::read_to_string(root.join("scenes/quick.ron"))
        .unwrap()
        .replace("Domain(lx: 0.05, lz: 0.05)", "Domain(lx: 0.1, lz: 0.05)");
    let big = dir.join("wide.ron");
    std::fs::write(&big, text).unwrap();
    let run = |out: &Path, extra: &[&str]| {
        Command::new(bin)
            .current_dir(root)
            .arg("run")
            .arg(&big)
            .arg("--tile-from")
            .arg(&src)
            .args(["--quiet", "--threads", "1", "--out"])
            .arg(out)
            .args([
                "--set",
                "time.duration=0.003",
                "--set",
                "output.profiles.start=0.001",
                "--set",
                "probes.profiles.start=0.001",
                "--set",
                "probes.point.start=0.001",
            ])
            .args(extra)
            .output()
            .unwrap()
    };
    let whole = dir.join("whole");
    let o = run(&whole, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["steps"], 300, "{summary}");
    assert_eq!(summary["particles"], 4000, "two tiles of 2,000: {summary}");
    // interrupted and resumed: the same thermo as the whole run
    let split = dir.join("split");
    let o = run(&split, &["--stop-after-steps", "120"]);
    assert!(
        !o.status.success(),
        "the interrupted run reports its interruption"
    );
    let o = run(&split, &["--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = |d: &Path| {
        std::fs::read_to_string(d.join("thermo.csv"))
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    assert_eq!(rows(&whole), rows(&split));
    // without the option the wide scene would pack and settle its own bed: a resume without it
    // is refused (the scene differs from the checkpoint's)
    let o = Command::new(bin)
        .current_dir(root)
        .arg("run")
        .arg(&big)
        .args(["--quiet", "--resume", "--out"])
        .arg(&split)
        .args([
            "--set",
            "time.duration=0.003",
            "--set",
            "output.profiles.start=0.001",
            "--set",
            "probes.profiles.start=0.001",
            "--set",
            "probes.point.start=0.001",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("the scene differs"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
