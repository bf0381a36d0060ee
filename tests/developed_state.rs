//! The committed developed flow (`docs/results/states/chute25_dev_th25_s1/`): it decompresses
//! to the recorded checksum, granlift reads it as a chute25 state at t = 70 s (its own
//! SHA-256 is checked on reading), it is the state the campaign sweeps look for (same cache
//! name, counted as finished), and a run started from it continues the flow. Needs `xz`
//! (xz-utils, installed by .ci/run).

use granlift::app::sweep::{Plan, finished};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn state_dir() -> PathBuf {
    root().join("docs/results/states/chute25_dev_th25_s1")
}

/// The decompressed checkpoint in a fresh temporary folder laid out as a sweep cache entry.
fn restored(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granlift-state-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let o = Command::new("xz")
        .arg("-dc")
        .arg(state_dir().join("checkpoint.bin.xz"))
        .output()
        .expect("xz runs (xz-utils; .ci/run installs it)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(dir.join("checkpoint.bin"), &o.stdout).unwrap();
    for f in ["summary.json", "scene.ron", "input.ron"] {
        std::fs::copy(state_dir().join(f), dir.join(f)).unwrap();
    }
    dir
}

#[test]
fn the_committed_flow_is_intact_and_is_the_campaigns_starting_state() {
    let dir = restored("plan");
    let bytes = std::fs::read(dir.join("checkpoint.bin")).unwrap();
    let sum: String = Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let recorded = std::fs::read_to_string(state_dir().join("checkpoint.bin.sha256")).unwrap();
    assert_eq!(
        sum,
        recorded.trim(),
        "checkpoint.bin.xz decompresses to the recorded file"
    );
    let (scene, _, _) = granlift::scene::load(&root().join("scenes/chute25.ron")).unwrap();
    let ck = granlift::output::checkpoint::read_for(&dir.join("checkpoint.bin"), &scene)
        .expect("granlift reads it (its checksum included)");
    assert_eq!(ck.meta.step, 7_000_000, "70 s at dt = 1e-5 s");
    assert_eq!(ck.state.n(), 16_000);
    // every campaign sweep (and fig7_short) develops into this very cache entry, and counts
    // the committed one as finished
    for sweep in [
        "scenes/sweeps/campaign25/fig7_large.ron",
        "scenes/sweeps/campaign25/fig7_small.ron",
        "scenes/sweeps/campaign25/fig8.ron",
        "scenes/sweeps/campaign25/fig12.ron",
        "scenes/sweeps/fig7_short.ron",
    ] {
        let plan = Plan::load(
            &root().join(sweep),
            &dir.join("out"),
            Some(&dir),
            &[],
            false,
        )
        .unwrap();
        assert_eq!(plan.flows.len(), 1, "{sweep}");
        let flow = &plan.flows[0];
        assert_eq!(
            flow.dir.file_name().unwrap(),
            "dev_afe77d330680cb7b",
            "{sweep}: docs/results/states/restore.sh and the README name this folder"
        );
        assert_eq!(finished(&dir, &flow.scene), Ok(true), "{sweep}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_run_continues_from_the_committed_flow() {
    let dir = restored("run");
    let out = dir.join("run");
    // 20 steps of the flow: the chute25 scene from the state, its outputs from t = 70 s
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(root())
        .args(["run", "scenes/chute25.ron", "--from"])
        .arg(&dir)
        .args([
            "--set",
            "time.duration=70.0002",
            "--set",
            "output.profiles.start=70.0",
            "--set",
            "probes=Probes()",
            "--quiet",
            "--threads",
            "1",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["steps"], 7_000_020);
    // still the developed flow: the bed moves at about 3 m/s down the chute
    let ux = s["mean_ux_m_s"].as_f64().unwrap();
    assert!((2.5..3.5).contains(&ux), "mean u_x {ux} m/s");
    let _ = std::fs::remove_dir_all(dir);
}
