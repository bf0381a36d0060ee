//! `--set key=value` and the validation of numbers, through the real CLI: each example of
//! the docs, a typo'd key, a bad value, an index out of range, the recorded `scene.ron`,
//! the sweep cache key; the issue's named holes (a 1e308 box that used to panic in `run`,
//! a NaN probe height that used to report P = 0) refused with exit status 2.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-set-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

/// `(exit status, stdout, stderr)` of granlift with `args`, run in the repository root.
fn granlift(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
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

/// Bad input: exit 2, no panic, and every `needles` in stderr.
fn refused(args: &[&str], needles: &[&str]) {
    let (code, _, err) = granlift(args);
    assert_eq!(code, 2, "{args:?}: exit {code}\n{err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in\n{err}");
    }
}

#[test]
fn each_documented_example_is_applied_and_checked() {
    let (code, out, err) = granlift(&[
        "check",
        "scenes/chute25.ron",
        "--set",
        "time.dt=5e-6",
        "--set",
        "gravity.theta_deg=26",
        "--set",
        "contact.normal=Hooke(k_n:2e5)",
        "--set",
        "species[1].density=3000",
    ]);
    assert_eq!(code, 0, "{err}");
    // dt: 40 s at 5e-6 s
    assert!(out.contains("5.000e-6 s, 8000000 steps"), "{out}");
    // Hooke at k_n = 2e5 N/m between two 5 mm beds: t_c = π sqrt(m*/k_n) (undamped
    // estimate; the Eq8 damping on a linear spring changes it by well under 1 %), so
    // 6.35e-5 s, printed with four decimals
    assert!(
        out.contains("bed–bed                      t_c = 6.35"),
        "{out}"
    );
    // a density of 3000 for the base species changes nothing in the bed–base pair's m*
    // (glued partner: m* = the mobile mass) but the scene stays valid
    assert!(out.contains("valid"), "{out}");
}

#[test]
fn a_typo_in_a_key_is_answered_with_did_you_mean() {
    refused(
        &["check", "scenes/chute25.ron", "--set", "time.dtt=5e-6"],
        &[
            "--set time.dtt=5e-6",
            "unknown field `dtt`",
            "did you mean `dt`",
        ],
    );
    refused(
        &[
            "check",
            "scenes/chute25.ron",
            "--set",
            "gravty.theta_deg=26",
        ],
        &["unknown field `gravty`", "did you mean `gravity`"],
    );
}

#[test]
fn a_bad_value_names_the_set_argument() {
    refused(
        &["check", "scenes/chute25.ron", "--set", "time.dt=abc"],
        &["--set time.dt=abc", "Expected float"],
    );
    refused(
        &["check", "scenes/chute25.ron", "--set", "time.dt=-1e-5"],
        &[
            "--set time.dt=-1e-5",
            "positive number",
            "allowed: (0, 1] s",
        ],
    );
    refused(
        &[
            "check",
            "scenes/chute25.ron",
            "--set",
            "gravity.theta_deg=NaN",
        ],
        &["--set gravity.theta_deg=NaN", "within ±90°"],
    );
    refused(
        &["check", "scenes/chute25.ron", "--set", "time.dt"],
        &["expected key=value"],
    );
}

#[test]
fn an_index_out_of_range_says_how_long_the_list_is() {
    refused(
        &[
            "check",
            "scenes/chute25.ron",
            "--set",
            "species[2].density=3000",
        ],
        &[
            "--set species[2].density=3000",
            "index 2 is out of range: `species` has 2 element(s)",
        ],
    );
}

/// A scene of two particles on a floor: runs 20 steps in milliseconds.
const TINY: &str = r#"Scene(
    name: "tiny",
    domain: Domain(lx: 0.05, lz: 0.05),
    gravity: Gravity(g: 9.81, theta_deg: 25.0),
    species: [Species(name: "bed", diameter: 0.005, density: 2500.0)],
    contact: Contact(
        normal: Hertz(k_n: 6.41e4),
        damping: Eq8(gamma_n: 23.01),
        tangential: Eq9History(k_t: 18314.3, gamma_t: 11.505, mu: 0.5),
    ),
    particles: [
        Particle(species: "bed", position: (0.01, 0.0025, 0.01)),
        Particle(species: "bed", position: (0.03, 0.0025, 0.03)),
    ],
    walls: [Wall(y: 0.0, facing: Up)],
    time: Time(dt: 1e-5, duration: 2e-4),
    output: Output(thermo_every: 10),
)
"#;

#[test]
fn the_run_records_the_scene_as_set() {
    let dir = tmp("record");
    let scene = dir.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let out = dir.join("run");
    let (code, _, err) = granlift(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
        "--set",
        "gravity.theta_deg=26",
        "--set",
        "species[0].density=3000",
        "--set",
        "time.unsafe_dt=true",
    ]);
    assert_eq!(code, 0, "{err}");
    let recorded = std::fs::read_to_string(out.join("scene.ron")).unwrap();
    assert!(recorded.contains("theta_deg: 26.0"), "{recorded}");
    assert!(recorded.contains("density: 3000.0"), "{recorded}");
    assert!(recorded.contains("unsafe_dt: true"), "{recorded}");
    // the recorded scene is a scene: it checks as it is
    let (code, _, err) = granlift(&["check", out.join("scene.ron").to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
}

/// The develop folders `sweep --plan` prints (named by the hash of the developing scene).
fn develop_dirs(extra: &[&str]) -> Vec<String> {
    let dir = tmp(&format!("plan{}", extra.len()));
    let mut args = vec![
        "sweep",
        "scenes/tests/sweep_tiny.ron",
        "--plan",
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (code, out, err) = granlift(&args);
    assert_eq!(code, 0, "{err}");
    let dirs: Vec<String> = out
        .lines()
        .filter_map(|l| l.strip_prefix("develop "))
        .filter_map(|l| l.split_whitespace().next())
        .map(|l| {
            Path::new(l)
                .file_name()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    assert!(!dirs.is_empty(), "{out}");
    dirs
}

#[test]
fn sweeps_with_different_sets_get_different_cache_keys() {
    let plain = develop_dirs(&[]);
    let a = develop_dirs(&["--set", "contact.tangential.mu=0.4"]);
    let b = develop_dirs(&["--set", "contact.tangential.mu=0.45"]);
    assert_ne!(plain, a);
    assert_ne!(a, b);
    // the same override gives the same key (the cache is reused)
    assert_eq!(a, develop_dirs(&["--set", "contact.tangential.mu=0.4"]));
    // `sweep.` keys change the sweep file: the development time is in the developing scene
    let c = develop_dirs(&["--set", "sweep.develop=0.31"]);
    assert_ne!(plain, c);
    refused(
        &[
            "sweep",
            "scenes/tests/sweep_tiny.ron",
            "--plan",
            "--set",
            "sweep.measure=NaN",
        ],
        &[
            "--set measure=NaN",
            "the measured time must be in (0, 1e15] s",
        ],
    );
    refused(
        &[
            "sweep",
            "scenes/tests/sweep_tiny.ron",
            "--plan",
            "--set",
            "sweep.mesure=1",
        ],
        &["did you mean `measure`"],
    );
}

#[test]
fn the_issues_named_holes_are_refused_with_exit_2() {
    let dir = tmp("holes");
    let chute = std::fs::read_to_string(root().join("scenes/chute25.ron")).unwrap();
    // `lx: 1e308` used to pass `check` and make `run` panic (capacity overflow)
    let big = dir.join("big.ron");
    std::fs::write(&big, chute.replace("lx: 0.1", "lx: 1e308")).unwrap();
    for cmd in ["check", "run"] {
        refused(
            &[
                cmd,
                big.to_str().unwrap(),
                "--out",
                dir.join("r").to_str().unwrap(),
            ][..if cmd == "run" { 4 } else { 2 }],
            &[
                "big.ron:9:24",
                "domain.lx",
                "found 1e308",
                "allowed: (0, 1000] m",
            ],
        );
    }
    assert!(!dir.join("r").join("summary.json").exists());
    // a point probe at y: NaN used to run and report P = 0
    refused(
        &[
            "run",
            "scenes/chute25.ron",
            "--out",
            dir.join("r2").to_str().unwrap(),
            "--set",
            "probes.point.y=NaN",
        ],
        &["--set probes.point.y=NaN", "probe height", "found NaN"],
    );
    // a NaN settling angle used to end in the watchdog
    refused(
        &[
            "check",
            "scenes/chute25.ron",
            "--set",
            "time.settle.theta_deg=NaN",
        ],
        &["time.settle.theta_deg", "within ±90°"],
    );
    // --duration is a positive number of seconds
    refused(
        &[
            "run",
            "scenes/chute25.ron",
            "--out",
            dir.join("r3").to_str().unwrap(),
            "--duration",
            "NaN",
        ],
        &["--duration must be a positive number of seconds, found NaN"],
    );
    // a bed larger than the machine, and the explicit override
    refused(
        &[
            "check",
            "scenes/chute25.ron",
            "--set",
            "bed.count=100000000000000",
        ],
        &["more than this machine has", "--allow-large"],
    );
    let (code, out, err) = granlift(&[
        "check",
        "scenes/chute25.ron",
        "--set",
        "bed.count=100000000000000",
        "--allow-large",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("valid"), "{out}");
}
