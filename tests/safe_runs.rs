//! Safe runs through the real binary: a folder that holds a run is refused unless `--force`
//! (which removes granlift's outputs and keeps the user's files) or `--resume`; a truncated,
//! corrupted or unknown-version checkpoint is a clear error on `run --resume` (exit 2), a
//! format-1 checkpoint (before checksums) is read; malformed CSV and JSON outputs are errors
//! with file, line and column in `lift` and `plot`; the provenance of every output.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// 20 particles, 200 steps: the scene of the committed format-1 checkpoint.
const TINY: &str = "tests/fixtures/checkpoint_format1.ron";
/// 300 particles and an intruder on a spring, 2,000 steps.
const INTRUDER: &str = "tests/fixtures/tiny_intruder.ron";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-safe-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn granlift(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("granlift runs")
}

fn run(scene: &str, out: &Path, extra: &[&str]) -> Output {
    let mut a = vec![
        "run",
        scene,
        "--threads",
        "1",
        "--out",
        out.to_str().unwrap(),
    ];
    a.extend_from_slice(extra);
    granlift(&a)
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// The exit status and stderr of a failed command.
fn failed(o: &Output) -> (i32, String) {
    (
        o.status.code().expect("exited, not killed"),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

#[test]
fn a_folder_with_a_run_is_refused_and_force_replaces_only_granlifts_files() {
    let d = tmp("refuse");
    ok(&run(TINY, &d, &["--quiet"]));
    // what a user keeps there, and what granlift left from before (a figure, a frame)
    std::fs::write(d.join("notes.txt"), "mine").unwrap();
    std::fs::write(d.join("fig5a_pressure.svg"), "<svg>old</svg>").unwrap();
    std::fs::create_dir_all(d.join("frames")).unwrap();
    std::fs::write(d.join("frames/frame_000000100.vtu"), "old").unwrap();
    let summary = std::fs::read(d.join("summary.json")).unwrap();
    let (code, err) = failed(&run(TINY, &d, &["--quiet"]));
    assert_eq!(code, 2, "{err}");
    for want in [
        "already holds a run",
        "summary.json, thermo.csv, checkpoint.bin",
        "--resume --out",
        "--force --out",
    ] {
        assert!(err.contains(want), "`{want}` in: {err}");
    }
    assert_eq!(std::fs::read(d.join("summary.json")).unwrap(), summary);
    assert!(d.join("fig5a_pressure.svg").exists(), "nothing touched");
    // --force: the old outputs go, the user's file stays, the run is written afresh
    ok(&run(TINY, &d, &["--quiet", "--force"]));
    assert_eq!(
        std::fs::read_to_string(d.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(
        !d.join("fig5a_pressure.svg").exists(),
        "stale figure removed"
    );
    assert!(!d.join("frames").exists(), "stale frames removed");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["steps"], 200);
    // --force with --resume is a contradiction
    let (code, err) = failed(&run(TINY, &d, &["--force", "--resume"]));
    assert_eq!(code, 2, "{err}");
    // an empty or new folder needs neither
    let e = tmp("refuse-new");
    ok(&run(TINY, &e, &["--quiet"]));
    for p in [d, e] {
        let _ = std::fs::remove_dir_all(p);
    }
}

/// A run stopped with a checkpoint after 50 of its 200 steps (exit 130), in `name`.
fn stopped_run(name: &str) -> PathBuf {
    let d = tmp(name);
    let o = run(TINY, &d, &["--quiet", "--stop-after-steps", "50"]);
    assert_eq!(
        o.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    d
}

/// A copy of a stopped run whose checkpoint is `f(bytes)`, and its `run --resume`.
fn resume_damaged(src: &Path, name: &str, f: impl Fn(&mut Vec<u8>)) -> (PathBuf, Output) {
    let d = tmp(name);
    copy_dir(src, &d);
    let mut b = std::fs::read(d.join("checkpoint.bin")).unwrap();
    f(&mut b);
    std::fs::write(d.join("checkpoint.bin"), b).unwrap();
    let o = run(TINY, &d, &["--resume"]);
    (d, o)
}

/// A change made to a checkpoint's bytes.
type Damage = Box<dyn Fn(&mut Vec<u8>)>;

#[test]
fn damaged_checkpoints_are_refused_on_resume_and_format_1_is_read() {
    let src = stopped_run("ck-src");
    let len = std::fs::read(src.join("checkpoint.bin")).unwrap().len();
    let cases: [(&str, Damage, &[&str]); 4] = [
        (
            "truncated",
            Box::new(|b: &mut Vec<u8>| b.truncate(b.len() * 2 / 3)),
            &[
                "is truncated",
                &format!("a complete one with its metadata has {len}"),
                "--force",
            ],
        ),
        (
            "flipped",
            Box::new(|b: &mut Vec<u8>| {
                let k = b.len() - 200;
                b[k] ^= 0x01;
            }),
            &["is corrupt", "checksum does not match", "--force"],
        ),
        (
            "future",
            Box::new(|b: &mut Vec<u8>| b[14..18].copy_from_slice(&9u32.to_le_bytes())),
            &["checkpoint format 9", "reads formats 1 and 2"],
        ),
        (
            "stranger",
            Box::new(|b: &mut Vec<u8>| b[0] = b'X'),
            &["is not a granlift checkpoint"],
        ),
    ];
    for (name, f, wants) in cases {
        let (d, o) = resume_damaged(&src, name, f);
        let (code, err) = failed(&o);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(
            err.contains("checkpoint.bin"),
            "{name} names the file: {err}"
        );
        for w in wants {
            assert!(err.contains(w), "{name}: `{w}` in: {err}");
        }
        let _ = std::fs::remove_dir_all(d);
    }
    // format 1, as granlift wrote it before checksums: this layout without the SHA-256
    // trailer, version 1 in the header
    let (legacy, o) = resume_damaged(&src, "legacy", |b| {
        b.truncate(b.len() - 32);
        b[14..18].copy_from_slice(&1u32.to_le_bytes());
    });
    let err = ok(&o);
    assert!(err.contains("format 1 (no checksum)"), "{err}");
    // and it continues exactly as the checksummed one does
    let (current, o) = resume_damaged(&src, "current", |_| {});
    ok(&o);
    assert_eq!(
        std::fs::read(legacy.join("thermo.csv")).unwrap(),
        std::fs::read(current.join("thermo.csv")).unwrap(),
        "a format-1 resume gives the same rows"
    );
    for p in [src, legacy, current] {
        let _ = std::fs::remove_dir_all(p);
    }
}

/// Replace line `line` (1-based) of a file.
fn edit_line(path: &Path, line: usize, f: impl Fn(&str) -> String) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[line - 1] = f(&lines[line - 1]);
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

/// The line number of the first data row of a granlift CSV (after `#` lines and the header).
fn first_row(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().position(|l| !l.starts_with('#')).unwrap() + 2
}

#[test]
fn malformed_outputs_are_errors_with_file_line_and_column() {
    let good = tmp("readers");
    ok(&run(INTRUDER, &good, &["--quiet"]));
    // the clean folder evaluates and plots
    ok(&granlift(&["lift", good.to_str().unwrap()]));
    let case = |name: &str, file: &str, f: &dyn Fn(&Path)| -> PathBuf {
        let d = tmp(name);
        copy_dir(&good, &d);
        f(&d.join(file));
        d
    };
    // a word where a number belongs: thermo.csv row 3, column 3 (kinetic_energy_j)
    let d = case("bad-word", "thermo.csv", &|p| {
        let n = first_row(p) + 2;
        edit_line(p, n, |l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f[2] = "oops";
            f.join(",")
        });
    });
    let th = d.join("thermo.csv");
    let n = first_row(&th) + 2;
    let col = std::fs::read_to_string(&th)
        .unwrap()
        .lines()
        .nth(n - 1)
        .unwrap()
        .find("oops")
        .unwrap()
        + 1;
    let (code, err) = failed(&granlift(&["lift", d.to_str().unwrap()]));
    assert_eq!(code, 1, "{err}");
    let want = format!(
        "{}:{n}:{col}: `oops` in column 3 `kinetic_energy_j` is not a number",
        th.display()
    );
    assert!(err.contains(&want), "want {want}\n in {err}");
    // a row cut short: tether.csv's last row loses its spring force
    let d2 = case("bad-short", "tether.csv", &|p| {
        let n = std::fs::read_to_string(p).unwrap().lines().count();
        edit_line(p, n, |l| l.rsplit_once(',').unwrap().0.to_string());
    });
    let (code, err) = failed(&granlift(&["lift", d2.to_str().unwrap()]));
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("tether.csv:") && err.contains("missing value for column 3 `spring_force_n`"),
        "{err}"
    );
    // an empty field in profiles.csv: `plot` names it
    let d3 = case("bad-empty", "profiles.csv", &|p| {
        let n = first_row(p);
        edit_line(p, n, |l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f[1] = "";
            f.join(",")
        });
    });
    let prof = d3.join("profiles.csv");
    let n = first_row(&prof);
    let text = std::fs::read_to_string(&prof).unwrap();
    let col = text.lines().nth(n - 1).unwrap().find(',').unwrap() + 2;
    let (code, err) = failed(&granlift(&["plot", d3.to_str().unwrap()]));
    assert_eq!(code, 1, "{err}");
    let want = format!(
        "{}:{n}:{col}: missing value for column 2 `phi` (empty field)",
        prof.display()
    );
    assert!(err.contains(&want), "want {want}\n in {err}");
    // a broken summary.json: line and column from the JSON parser
    let d4 = case("bad-json", "summary.json", &|p| {
        let t = std::fs::read_to_string(p).unwrap();
        std::fs::write(p, t.replacen("\"steps\": 2000", "\"steps\": 2000x", 1)).unwrap();
    });
    let (code, err) = failed(&granlift(&["plot", d4.to_str().unwrap()]));
    assert_eq!(code, 1, "{err}");
    let line = std::fs::read_to_string(d4.join("summary.json"))
        .unwrap()
        .lines()
        .position(|l| l.contains("2000x"))
        .unwrap()
        + 1;
    assert!(err.contains(&format!("summary.json:{line}:")), "{err}");
    // a sweep folder's case result that does not parse
    let sw = tmp("bad-sweep");
    std::fs::create_dir_all(&sw).unwrap();
    std::fs::write(sw.join("sweep.csv"), "# granlift\nd_over_dp\n").unwrap();
    std::fs::write(sw.join("lift_d1.json"), "{\n \"lift\": \"high\"\n}\n").unwrap();
    let (code, err) = failed(&granlift(&["plot", sw.to_str().unwrap()]));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("lift_d1.json:2:"), "{err}");
    for p in [good, d, d2, d3, d4, sw] {
        let _ = std::fs::remove_dir_all(p);
    }
}

fn tool(cmd: &str, args: &[&str]) -> String {
    let o = Command::new(cmd)
        .current_dir(root())
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("`{cmd}` must be installed for the provenance test: {e}"));
    assert!(
        o.status.success(),
        "{cmd} {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

#[test]
fn every_output_records_commit_compiler_simd_threads_and_cpu() {
    let head = tool("git", &["rev-parse", "HEAD"]);
    let dirty = !tool(
        "git",
        &[
            "status",
            "--porcelain",
            "--",
            "src",
            "build.rs",
            "Cargo.toml",
            "Cargo.lock",
        ],
    )
    .is_empty();
    let rustc = tool("rustc", &["-V"]);
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into());
    let o = granlift(&["--version"]);
    let v = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success());
    for want in [
        format!("commit: {head} ({})", if dirty { "dirty" } else { "clean" }),
        format!("rustc: {rustc}"),
        format!("cpu: {cpu}"),
    ] {
        assert!(v.contains(&want), "`{want}` in --version: {v}");
    }
    assert!(
        v.contains("simd: avx512f") || v.contains("simd: avx2") || v.contains("simd: scalar"),
        "{v}"
    );
    // a run's summary.json, its CSV headers, and lift.json
    let d = tmp("provenance");
    ok(&run(INTRUDER, &d, &["--quiet"]));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
    let p = &s["provenance"];
    assert_eq!(p["git_commit"], head.as_str());
    assert_eq!(p["git_dirty"], dirty);
    assert_eq!(p["rustc"], rustc.as_str());
    assert_eq!(p["threads"], 1, "the run's --threads");
    assert_eq!(p["cpu"], cpu.as_str());
    assert!(v.contains(&format!("simd: {}", p["simd"].as_str().unwrap())));
    for f in ["thermo.csv", "tether.csv", "profiles.csv"] {
        let t = std::fs::read_to_string(d.join(f)).unwrap();
        let line = t
            .lines()
            .find(|l| l.starts_with("# provenance:"))
            .unwrap_or_else(|| panic!("{f}: {t}"));
        assert!(
            line.contains(&head) && line.contains(&rustc) && line.contains(&cpu),
            "{f}: {line}"
        );
    }
    ok(&granlift(&["lift", d.to_str().unwrap()]));
    let l: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("lift.json")).unwrap()).unwrap();
    assert_eq!(l["provenance"]["git_commit"], head.as_str());
    assert_eq!(l["provenance"]["rustc"], rustc.as_str());
    assert_eq!(
        l["run_provenance"], s["provenance"],
        "the run's, from its summary.json"
    );
    let _ = std::fs::remove_dir_all(d);
}
