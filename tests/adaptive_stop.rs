//! The adaptive stop (`time.until_se`): a run stops itself at the first check step whose lift
//! SE reaches the target, and the same run interrupted (checkpoint) and resumed stops at the
//! same step with identical outputs. Real runs of `scenes/tests/resume.ron` (1500 particles,
//! an intruder, 0.25 s cap).

use granlift::app::adaptive_stop::StopRule;
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_granlift")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-stop-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

fn run(scene: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(bin())
        .current_dir(root())
        .arg("run")
        .arg(scene)
        .args(["--quiet", "--threads", "1", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("granlift starts")
}

fn steps(out: &Path) -> u64 {
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    s["steps"].as_u64().unwrap()
}

/// `resume.ron` with an adaptive stop of target `se` over at least `min` correlation times,
/// checked every 2000 steps.
fn scene_with(dir: &Path, se: Option<(f64, f64)>) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenes/tests/resume.ron")).unwrap();
    let old = "time: Time(dt: 1e-5, duration: 0.25, settle: Settle(duration: 0.05)),";
    assert!(text.contains(old), "resume.ron's time line changed");
    let new = match se {
        Some((se, min)) => format!(
            "time: Time(dt: 1e-5, duration: 0.25, settle: Settle(duration: 0.05), until_se: UntilSe(se: {se:e}, check_every: 2000, min_t_over_tau: {min:e}, min_avg_s: 0.0)),"
        ),
        None => old.to_string(),
    };
    let p = dir.join(if se.is_some() { "stop.ron" } else { "full.ron" });
    std::fs::write(&p, text.replace(old, &new)).unwrap();
    p
}

#[test]
fn a_run_stops_itself_and_a_resumed_one_at_the_same_step() {
    let d = tmp("stop");
    // 1. the whole run, to know the SE at every check step
    let full = d.join("full");
    let o = run(&scene_with(&d, None), &full, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let tether = std::fs::read_to_string(full.join("tether.csv")).unwrap();
    let thermo = std::fs::read_to_string(full.join("thermo.csv")).unwrap();
    let (s, _, _) = granlift::scene::load(&scene_with(&d, Some((1.0, 0.0)))).unwrap();
    let rule = StopRule::of(&s).unwrap();
    let total = steps(&full);
    // a file's prefix up to a step (t = step·dt in column `col`)
    let prefix_of = |text: &str, col: usize, step: u64| -> String {
        let mut out = String::new();
        for l in text.lines() {
            let data = !l.starts_with('#') && l.as_bytes()[0].is_ascii_digit();
            if data {
                let t: f64 = l.split(',').nth(col).unwrap().parse().unwrap();
                if (t / 1e-5).round() as u64 > step {
                    break;
                }
            }
            out += l;
            out += "\n";
        }
        out
    };
    let prefix = |step: u64| prefix_of(&tether, 0, step);
    // the SE the run sees at a check step: over the window `lift` would choose from the
    // thermo and tether series written so far
    let se_at = |step: u64| -> Option<(f64, f64, f64)> {
        let p = d.join("prefix");
        std::fs::create_dir_all(&p).unwrap();
        std::fs::write(p.join("tether.csv"), prefix(step)).unwrap();
        std::fs::write(p.join("thermo.csv"), prefix_of(&thermo, 1, step)).unwrap();
        rule.window_se(&p, &s).unwrap()
    };
    let checks: Vec<(u64, f64, f64, f64)> = (1..)
        .map(|k| k * 2000)
        .take_while(|&c| c < total)
        .filter_map(|c| se_at(c).map(|(se, n, t)| (c, se, n, t)))
        .collect();
    assert!(checks.len() >= 4, "checks with an SE: {checks:?}");
    // the target: the SE at the third check, over at least the T/τ of the second; the
    // predicted stop is the first check that meets both (possibly earlier, since neither
    // the SE nor T/τ is monotone)
    let (target, min) = (checks[2].1, checks[1].2);
    let rule = StopRule {
        target_se: target,
        min_t_over_tau: min,
        min_avg_s: 0.0,
        ..rule
    };
    let stop = checks
        .iter()
        .find(|c| rule.satisfied(c.1, c.2, c.3))
        .unwrap()
        .0;
    assert!(stop < total);
    let scene = scene_with(&d, Some((target, min)));
    let a = d.join("a");
    let o = run(&scene, &a, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        steps(&a),
        stop,
        "stopped at the first check that reached {target}"
    );
    let (sa, _, _) = granlift::scene::load(&scene).unwrap();
    assert_eq!(
        granlift::app::sweep::finished(&a, &sa),
        Ok(true),
        "a run its adaptive stop ended counts as finished (a sweep collects it, never reruns it)"
    );
    // the average `lift` quotes for the stopped run is the one the stop judged: it meets the
    // target over enough correlation times
    let r = granlift::lift::experiment::evaluate(&a, None, std::f64::consts::PI / 6.0).unwrap();
    assert!(
        r.lift_se <= target * (1.0 + 1e-9) && r.lift_t_over_tau >= min,
        "lift quotes {} over T/tau {} for a run stopped at {target} over {min}",
        r.lift_se,
        r.lift_t_over_tau
    );
    let ta = std::fs::read_to_string(a.join("tether.csv")).unwrap();
    assert_eq!(
        ta,
        prefix(stop),
        "the stopped run's tether series is the full run's"
    );
    // 2. interrupted a little before the stop step, then resumed
    let b = d.join("b");
    let n = (stop - 1500).to_string();
    let o = run(&scene, &b, &["--stop-after-steps", &n]);
    assert!(
        !o.status.success(),
        "the interrupted run reports its interruption"
    );
    assert!(steps(&b) < stop);
    let o = run(&scene, &b, &["--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(steps(&b), stop, "the resumed run stops at the same step");
    for f in ["tether.csv", "thermo.csv", "probe.csv"] {
        assert!(
            std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(),
            "{f} differs between the uninterrupted and the resumed run"
        );
    }
    let _ = std::fs::remove_dir_all(d);
}
