//! Reliability: bad input never panics and always explains itself; a killed run resumes
//! bit-identically; SIGINT checkpoints and says how to resume; a changed scene is refused on
//! resume; the watchdog stops a diverging run with a diagnosis; frames open in independent
//! readers (meshio for VTK, a LAMMPS-dump parser written from the LAMMPS docs).

use proptest::prelude::*;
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
    let p = std::env::temp_dir().join(format!("granlift-rel-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn granlift(args: &[&str]) -> std::process::Output {
    Command::new(bin())
        .current_dir(root())
        .args(args)
        .output()
        .expect("granlift starts")
}

#[test]
fn every_bad_scene_fails_cleanly_with_its_message() {
    let dir = root().join("tests/bad_scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 30,
        "at least 30 bad scenes, found {}",
        files.len()
    );
    let mut failures = vec![];
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let expect = text
            .lines()
            .find_map(|l| l.strip_prefix("// expect: "))
            .expect("an expect line");
        let o = granlift(&["check", f.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        let ok = !o.status.success()
            && o.status.code() != Some(101)
            && !err.contains("panicked")
            && err.contains(expect);
        if !ok {
            failures.push(format!(
                "{}: exit {:?}, expected `{expect}` in:\n{err}",
                f.display(),
                o.status.code()
            ));
        }
        // the error names the file
        if !err.contains(f.file_name().unwrap().to_str().unwrap()) {
            failures.push(format!("{}: error does not name the file", f.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // a missing file is an error too
    let o = granlift(&["check", "scenes/does_not_exist.ron"]);
    assert!(
        !o.status.success()
            && String::from_utf8_lossy(&o.stderr).contains("cannot read scene file")
    );
}

fn mutate(text: &str, ops: &[(u8, usize, usize)]) -> String {
    let mut s: Vec<char> = text.chars().collect();
    const CHARS: &[char] = &[
        '(', ')', '[', ']', ',', ':', '"', '0', '9', '.', 'e', '-', '+', 'x', '_', ' ', '\n', '/',
        '*',
    ];
    const NUMS: &[&str] = &[
        "0",
        "-1",
        "1e300",
        "-1e-300",
        "NaN",
        "inf",
        "1e-30",
        "123456789012",
        "0.0",
        "2",
    ];
    for &(op, a, b) in ops {
        if s.is_empty() {
            break;
        }
        let i = a % s.len();
        match op % 5 {
            0 => {
                let j = (i + b % 8).min(s.len());
                s.drain(i..j);
            }
            1 => s.insert(i, CHARS[b % CHARS.len()]),
            2 => {
                // replace the number that starts at or after i
                let text: String = s.iter().collect();
                if let Some(k) = text[text.char_indices().nth(i).map(|c| c.0).unwrap_or(0)..]
                    .find(|c: char| c.is_ascii_digit())
                {
                    let start = text.char_indices().nth(i).map(|c| c.0).unwrap_or(0) + k;
                    let end = text[start..]
                        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                        .map(|e| start + e)
                        .unwrap_or(text.len());
                    let new = format!("{}{}{}", &text[..start], NUMS[b % NUMS.len()], &text[end..]);
                    s = new.chars().collect();
                }
            }
            3 => {
                let text: String = s.iter().collect();
                let lines: Vec<&str> = text.lines().collect();
                let k = b % lines.len().max(1);
                let mut l2: Vec<&str> = lines.clone();
                if k < lines.len() {
                    l2.insert(k, lines[k]);
                }
                s = l2.join("\n").chars().collect();
            }
            _ => {
                let j = b % s.len();
                s.swap(i, j);
            }
        }
    }
    s.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, .. ProptestConfig::default() })]

    /// Mutated scene files never make loading (parse + validation + the derived numbers of
    /// `check`) panic.
    #[test]
    fn mutated_scenes_never_panic(which in 0usize..3, ops in proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>()), 1..6)) {
        let files = ["scenes/quick.ron", "scenes/chute25.ron", "scenes/tests/resume.ron"];
        let text = std::fs::read_to_string(root().join(files[which])).unwrap();
        let m = mutate(&text, &ops);
        let r = std::panic::catch_unwind(|| {
            if let Ok((scene, _, _)) = granlift::scene::load_text(Path::new("mutated.ron"), m.clone()) {
                let _ = granlift::app::check::report(&scene, &[]);
            }
        });
        prop_assert!(r.is_ok(), "panic on:\n{m}");
    }
}

/// Scenes round-trip through their RON form (what `scene.ron` in a run folder holds).
#[test]
fn shipped_scenes_round_trip() {
    for f in [
        "scenes/quick.ron",
        "scenes/chute25.ron",
        "scenes/tests/resume.ron",
    ] {
        let (s, _, _) = granlift::scene::load(&root().join(f)).unwrap();
        let text = granlift::scene::to_ron(&s);
        let (back, _, _) = granlift::scene::load_text(Path::new("rt.ron"), text).unwrap();
        assert_eq!(s, back, "{f}");
    }
}

fn run_to_end(out: &Path, extra: &[&str]) {
    let mut args = vec![
        "run",
        "scenes/tests/resume.ron",
        "--quiet",
        "--threads",
        "1",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = granlift(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn wait_for_checkpoint(out: &Path, min_step: u64) {
    let t0 = Instant::now();
    loop {
        if let Ok(b) = std::fs::read(out.join("checkpoint.bin")) {
            // the JSON metadata follows the 14-byte magic, version and length
            if b.len() > 26 {
                let len = u64::from_le_bytes(b[18..26].try_into().unwrap()) as usize;
                if let Ok(v) =
                    serde_json::from_slice::<serde_json::Value>(&b[26..26 + len.min(b.len() - 26)])
                    && v["step"].as_u64().unwrap_or(0) >= min_step
                {
                    return;
                }
            }
        }
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no checkpoint appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn state_of(dir: &Path) -> (granlift::state::State, Vec<(u32, u32, glam::DVec3)>) {
    let ck = granlift::output::checkpoint::read(&dir.join("checkpoint.bin"), &|s| {
        [0.0025, 0.005, 0.005][s as usize]
    })
    .unwrap();
    (ck.state, ck.history)
}

#[test]
fn a_killed_run_resumes_bit_identically() {
    let (a, b) = (tmp("kill-a"), tmp("kill-b"));
    run_to_end(&a, &[]);
    let mut child = Command::new(bin())
        .current_dir(root())
        .args([
            "run",
            "scenes/tests/resume.ron",
            "--quiet",
            "--threads",
            "1",
            "--out",
            b.to_str().unwrap(),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for_checkpoint(&b, 1);
    child.kill().unwrap(); // SIGKILL
    let st = child.wait().unwrap();
    assert!(!st.success(), "the run was killed before it finished");
    run_to_end(&b, &["--resume"]);
    for f in [
        "thermo.csv",
        "tether.csv",
        "profiles.csv",
        "probe.csv",
        "probe_histogram.csv",
        "dump.lammpstrj",
        "frames.pvd",
    ] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs after kill + resume");
    }
    let (sa, ha) = state_of(&a);
    let (sb, hb) = state_of(&b);
    assert_eq!(sa, sb, "final state");
    assert_eq!(ha, hb, "final contact histories");
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn sigint_checkpoints_and_a_changed_scene_is_refused() {
    let b = tmp("int");
    let child = Command::new(bin())
        .current_dir(root())
        .args([
            "run",
            "scenes/tests/resume.ron",
            "--threads",
            "1",
            "--out",
            b.to_str().unwrap(),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_checkpoint(&b, 1);
    let k = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(k.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("resume with: granlift run"), "{err}");
    // a changed scene is refused
    let changed = std::fs::read_to_string(root().join("scenes/tests/resume.ron"))
        .unwrap()
        .replace("seed: 11", "seed: 12");
    let p = b.join("changed.ron");
    std::fs::write(&p, changed).unwrap();
    let o = granlift(&[
        "run",
        p.to_str().unwrap(),
        "--quiet",
        "--resume",
        "--out",
        b.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("differs") && err.contains("seed"),
        "{err}"
    );
    // the same scene resumes and finishes
    run_to_end(&b, &["--resume"]);
    let _ = std::fs::remove_dir_all(b);
}

#[test]
fn the_watchdog_stops_an_unstable_run_with_a_diagnosis() {
    let b = tmp("wd");
    let text = std::fs::read_to_string(root().join("scenes/quick.ron"))
        .unwrap()
        .replace("dt: 1e-5,", "dt: 2e-4, unsafe_dt: true,");
    std::fs::create_dir_all(&b).unwrap();
    let p = b.join("unstable.ron");
    std::fs::write(&p, text).unwrap();
    let o = granlift(&[
        "run",
        p.to_str().unwrap(),
        "--quiet",
        "--out",
        b.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains("watchdog") && err.contains("suggested dt"),
        "{err}"
    );
    assert!(err.contains("particle id"), "names the particles: {err}");
    assert!(
        b.join("diagnosis.txt").exists() && b.join("checkpoint.bin").exists(),
        "diagnosis and last good checkpoint kept"
    );
    let (st, _) = state_of(&b);
    assert!(
        st.kin.iter().all(|k| k.x.is_finite()),
        "the kept state is finite"
    );
    let _ = std::fs::remove_dir_all(b);
}

#[test]
fn frames_open_in_independent_readers() {
    let out = tmp("frames");
    run_to_end(&out, &["--duration", "0.08"]);
    for (script, file) in [
        (
            "tests/tools/check_vtu.py",
            out.to_str().unwrap().to_string(),
        ),
        (
            "tests/tools/check_dump.py",
            out.join("dump.lammpstrj").to_str().unwrap().to_string(),
        ),
    ] {
        let o = Command::new("python3")
            .current_dir(root())
            .args([script, &file, "1517"])
            .output()
            .expect("python3 runs (CI installs it with meshio)");
        assert!(
            o.status.success(),
            "{script}: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let _ = std::fs::remove_dir_all(out);
}

/// A checkpoint written before the Advected rebuild test existed has no mean-flow profile:
/// starting from it (`bench --from`, `run --from`) must rebuild once and go on, not index
/// an empty profile (this panicked once).
#[test]
fn a_checkpoint_without_advect_profile_starts_cleanly() {
    let a = tmp("noadvect");
    run_to_end(&a, &["--duration", "0.01"]);
    let (resume, _, _) = granlift::scene::load(Path::new("scenes/tests/resume.ron"))
        .unwrap_or_else(|e| panic!("{}", e.message));
    let ck = granlift::output::checkpoint::read_for(&a.join("checkpoint.bin"), &resume).unwrap();
    let mut meta = ck.meta.clone();
    meta.advect = None;
    let old = a.join("old.bin");
    std::fs::write(
        &old,
        granlift::output::checkpoint::encode(&meta, &ck.state, &ck.history),
    )
    .unwrap();
    let o = granlift(&[
        "bench",
        "scenes/tests/resume.ron",
        "--from",
        old.to_str().unwrap(),
        "--steps",
        "50",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // and it stepped: 50 timed steps of every particle
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["steps"], 50);
    assert_eq!(r["particles"].as_u64(), Some(ck.state.n() as u64));
    assert!(r["particle_steps_per_s"].as_f64().unwrap() > 0.0);
    // a small scene fits the caches: no partner prefetch
    assert_eq!(r["prefetch"], false);
    let _ = std::fs::remove_dir_all(a);
}

/// `bench` on two threads reports the thread timing of the parallel passes (LAMMPS-style
/// min/avg/max): per section, each thread's busy time, whose per-pass maxima (the critical
/// path) bound every thread's sum from above and the passes' wall time from below; on one
/// thread there are no parallel passes and no table. Also where the contact pass does the
/// end of step (one block per thread: `systems::contact_pass::fused_end`), whose one pass the timing
/// splits into contact and integrate.
#[test]
fn bench_reports_thread_timing_on_two_threads() {
    let a = tmp("threadtimes");
    run_to_end(&a, &["--duration", "0.01"]);
    // the same scene without its intruder in two blocks instead of three, from its start
    let two_blocks = a.join("two_blocks.ron");
    let text = std::fs::read_to_string("scenes/tests/resume.ron").unwrap();
    let intruder = "    intruder: Intruder(diameter: 0.01, density: 2500.0, y0: 0.04),\n";
    assert!(text.contains("Neighbour(block: 512)") && text.contains(intruder));
    std::fs::write(
        &two_blocks,
        text.replacen("Neighbour(block: 512)", "Neighbour(block: 750)", 1)
            .replacen(intruder, "", 1),
    )
    .unwrap();
    let two_blocks = two_blocks.to_str().unwrap().to_string();
    let bench_scene = |scene: &str, threads: &str, json: bool| {
        let mut v = vec!["bench", scene, "--steps", "100", "--threads", threads];
        if scene != two_blocks {
            v.extend(["--from", a.to_str().unwrap()]);
        }
        if json {
            v.push("--json");
        }
        let o = granlift(&v);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o
    };
    let bench = |threads: &str, json: bool| bench_scene("scenes/tests/resume.ron", threads, json);
    let json = |o: std::process::Output| -> serde_json::Value {
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let fused = json(bench_scene(&two_blocks, "2", true));
    let r = json(bench("2", true));
    // three blocks on two threads: separate passes; two: the contact pass ends the steps
    // (all timed steps but the diagnostic ones)
    assert_eq!(r["end_in_contact_steps"], 0);
    // the core-to-core round trip: before and after the timed steps on two threads (absent
    // only when a batch of its rounds overran on a loaded machine: other tests share the
    // cores), never on one thread
    match r["core_round_trip_ns"].as_array() {
        Some(rtt) => assert!(
            rtt.len() == 2 && rtt.iter().all(|x| x.as_f64().is_some_and(|x| x > 10.0)),
            "{rtt:?}"
        ),
        None => assert!(r["core_round_trip_ns"].is_null(), "{r}"),
    }
    assert!(
        json(bench_scene(&two_blocks, "1", true))["core_round_trip_ns"].is_null(),
        "one thread: no round trip"
    );
    let fused_steps = fused["end_in_contact_steps"].as_u64().unwrap();
    assert!((90..=100).contains(&fused_steps), "{fused_steps}");
    assert_eq!(
        json(bench_scene(&two_blocks, "1", true))["end_in_contact_steps"],
        0
    );
    // resume.ron: 1500 particles in blocks of 512, so the contact and end-of-step passes run
    // on the team every step
    let times = |r: &serde_json::Value, section: &str| {
        let t = &r["thread_times"][section];
        let busy: Vec<f64> = t["busy_s"]
            .as_array()
            .unwrap_or_else(|| panic!("{section}: {t}"))
            .iter()
            .map(|b| b.as_f64().unwrap())
            .collect();
        assert_eq!(busy.len(), 2, "{section}: {t}");
        let (crit, wall) = (
            t["critical_s"].as_f64().unwrap(),
            t["in_passes_s"].as_f64().unwrap(),
        );
        assert!(busy.iter().all(|&b| b > 0.0), "{section}: {t}");
        assert!(crit <= wall && wall <= r["wall_s"].as_f64().unwrap(), "{t}");
        (t["passes"].as_u64().unwrap(), busy, crit, wall)
    };
    for section in ["contact", "integrate"] {
        let (passes, busy, crit, _) = times(&r, section);
        assert!(passes >= 100, "{section}");
        assert!(
            busy.iter().all(|&b| b <= crit),
            "{section}: {busy:?} {crit}"
        );
    }
    // one pass per fused step, split: contact takes each thread's contact time (the slowest
    // is its critical path), integrate the rest of the slowest part; a thread's end of step
    // overlaps the other's contacts, so only the sums are bounded by the critical path
    let (pc, bc, cc, wc) = times(&fused, "contact");
    let (pe, be, ce, we) = times(&fused, "integrate");
    assert!(pc >= fused_steps && pe >= fused_steps);
    assert!(bc.iter().all(|&b| b <= cc), "{bc:?} {cc}");
    for k in 0..2 {
        assert!(
            bc[k] + be[k] <= cc + ce,
            "thread {k}: {bc:?} {be:?} {cc} {ce}"
        );
    }
    assert!(wc + we <= fused["wall_s"].as_f64().unwrap());
    // the summary's shares are fractions of the wall time; the passes cover most of it
    let t = &r["thread_summary"];
    assert_eq!(t["threads"], 2, "{t}");
    let share = |k: &str| t[k].as_f64().unwrap();
    for k in ["serial", "imbalance", "overhead", "efficiency"] {
        assert!((0.0..=1.0).contains(&share(k)), "{k}: {t}");
    }
    assert!(
        share("serial") + share("imbalance") + share("overhead") < 1.0,
        "{t}"
    );
    let text = String::from_utf8_lossy(&bench("2", false).stdout).to_string();
    assert!(
        text.contains("Thread timing (2 threads") && text.contains("parallel efficiency"),
        "{text}"
    );
    let r: serde_json::Value = serde_json::from_slice(&bench("1", true).stdout).unwrap();
    assert_eq!(r["thread_times"], serde_json::json!({}));
    assert!(r["thread_summary"].is_null());
    let text = String::from_utf8_lossy(&bench("1", false).stdout).to_string();
    assert!(!text.contains("Thread timing"), "{text}");
    let _ = std::fs::remove_dir_all(a);
}

/// `bench --ab-prefetch` times both prefetch settings in one process: both get counted steps
/// (the first 40, rebuild and diagnostic steps left out), the speeds are finite, and the text
/// report says it. Timings are not asserted (this is a measurement, not a timed test).
#[test]
fn bench_ab_prefetch_reports_both_settings() {
    let a = tmp("abprefetch");
    run_to_end(&a, &["--duration", "0.01"]);
    let bench = |extra: &[&str]| {
        let mut v = vec![
            "bench",
            "scenes/tests/resume.ron",
            "--from",
            a.to_str().unwrap(),
        ];
        v.extend_from_slice(extra);
        granlift(&v)
    };
    let args = |json: bool| {
        let mut v = vec!["--steps", "200", "--ab-prefetch"];
        if json {
            v.push("--json");
        }
        bench(&v)
    };
    let o = args(true);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let ab = &r["ab_prefetch"];
    let (off, on) = (
        ab["off_steps"].as_u64().unwrap(),
        ab["on_steps"].as_u64().unwrap(),
    );
    // 160 steps after the first 40, in windows off, on, on, off: 80 each, less the
    // rebuild and diagnostic steps
    assert!(off + on <= 160 && off > 40 && on > 40, "{ab}");
    let s = ab["on_over_off"].as_f64().unwrap();
    assert!(s.is_finite() && s > 0.0, "{ab}");
    assert!(ab["off_ms_per_step"].as_f64().unwrap() > 0.0);
    // the run's own setting is reported as it would be without the comparison
    assert_eq!(r["prefetch"], false);
    let o = args(false);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("A/B partner prefetch") && text.contains("speed on/off"),
        "{text}"
    );
    // without the option there is no comparison
    let o = bench(&["--steps", "20", "--json"]);
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(r["ab_prefetch"].is_null());
    let _ = std::fs::remove_dir_all(a);
}
