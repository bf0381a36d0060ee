//! The speed switches are `bench` options, not environment variables: `--kernel scalar`
//! runs the baseline contact kernel and `--prefetch on|off` sets the partner prefetch, each
//! reported in the JSON, and neither changes a single bit of the state (the mean velocity and
//! contacts after the timed steps are printed in full and compared exactly).

use std::process::Command;

fn bench(extra: &[&str]) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["bench", "scenes/quick.ron", "--steps", "30", "--json"])
        .args(extra)
        .output()
        .expect("granlift starts");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn kernel_and_prefetch_switches_are_reported_and_change_no_bit() {
    let auto = bench(&[]);
    let scalar = bench(&["--kernel", "scalar", "--prefetch", "on"]);
    let off = bench(&["--prefetch", "off"]);
    assert_eq!(scalar["kernel"], "scalar");
    assert_eq!(scalar["prefetch"], true);
    assert_eq!(off["prefetch"], false);
    assert!(
        ["avx512f", "avx2", "scalar"].contains(&auto["kernel"].as_str().unwrap()),
        "{}",
        auto["kernel"]
    );
    for k in ["mean_ux_m_s", "contacts_per_particle", "rebuilds"] {
        assert_eq!(
            auto[k], scalar[k],
            "{k}: the scalar kernel gives the same bits"
        );
        assert_eq!(auto[k], off[k], "{k}: the prefetch changes no result");
    }
    // --prefetch and --ab-prefetch exclude each other
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "bench",
            "scenes/quick.ron",
            "--prefetch",
            "on",
            "--ab-prefetch",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot be used with"));
}
