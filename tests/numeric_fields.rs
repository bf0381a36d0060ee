//! The generated corpus of issue 29 item 8: every numeric literal of every shipped scene
//! (`scenes/*.ron`, `scenes/intruder/`, `scenes/scaling/`, `scenes/tests/`, the sweeps' base
//! scenes) and of every shipped sweep file replaced in turn by NaN, +inf, −inf, 0, −1 and
//! 1e308, each variant loaded through the library validation (the path `check`, `run`,
//! `bench` and `sweep` take). No variant may panic; no variant with a non-finite value or
//! 1e308 may be accepted; an accepted 0 or −1 must be in a field where that value is
//! physically allowed (the lists below, each entry with its reason); every refusal is a
//! spanned error (it points at a line of the file).

use granlift::app::sweep::load_inputs;
use granlift::scene::{finite, load_text, locate};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

const VALUES: &[&str] = &["NaN", "inf", "-inf", "0", "-1", "1e308"];

/// Fields where 0 is physically allowed: an inclination or a coordinate of 0, no damping,
/// no tangential spring or friction, no initial speed, no gap, no jitter, a plate at y = 0,
/// a tether of stiffness 0 (a free intruder), a lane spring of 0 (free in z), a window
/// starting at t = 0, no settling, no equilibration, seed 0, no gravity.
const ZERO_OK: &[&str] = &[
    "theta_deg",
    "gamma_n",
    "k_t",
    "gamma_t",
    "eta_t",
    "mu",
    "speed",
    "gap",
    "jitter_d",
    "plate_y",
    "y",
    "position",
    "velocity",
    "omega",
    "k_s",
    "lane_k_z",
    "k_z",
    "start",
    "duration",
    "equilibrate",
    "seed",
    "seeds",
    "g",
];

/// Fields where −1 is physically allowed: an inclination of −1° (uphill flow), coordinates
/// and velocity components, a plate or wall below y = 0.
const NEGATIVE_OK: &[&str] = &["theta_deg", "position", "velocity", "omega", "plate_y", "y"];

/// Byte ranges of the numeric literals outside comments and strings.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let m = locate::mask_text(text);
    let b = m.as_bytes();
    let mut out = vec![];
    let mut i = 0;
    while i < b.len() {
        let prev_ident =
            i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.');
        let starts = b[i].is_ascii_digit()
            || ((b[i] == b'-' || b[i] == b'+') && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        if starts && !prev_ident {
            let mut j = i + 1;
            while j < b.len()
                && (b[j].is_ascii_digit()
                    || b[j] == b'.'
                    || b[j] == b'_'
                    || ((b[j] == b'e' || b[j] == b'E')
                        && j + 1 < b.len()
                        && (b[j + 1].is_ascii_digit() || b[j + 1] == b'-' || b[j + 1] == b'+'))
                    || ((b[j] == b'-' || b[j] == b'+') && (b[j - 1] == b'e' || b[j - 1] == b'E')))
            {
                j += 1;
            }
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The field a literal at `at` belongs to: the nearest `name:` before it at its own depth
/// or an enclosing one (so `0.04` in `reference_diameters: [0.01, 0.04]` belongs to
/// `reference_diameters`, `0.1` in `position: (0.1, 0, 0)` to `position`).
fn field_of(text: &str, at: usize) -> String {
    let m = locate::mask_text(text);
    let b = m.as_bytes();
    let mut depth = 0i32;
    let mut i = at;
    while i > 0 {
        i -= 1;
        match b[i] {
            b')' | b']' => depth += 1,
            b'(' | b'[' => depth -= 1,
            b':' if depth <= 0 => {
                let mut e = i;
                while e > 0 && b[e - 1].is_ascii_whitespace() {
                    e -= 1;
                }
                let mut s = e;
                while s > 0 && (b[s - 1].is_ascii_alphanumeric() || b[s - 1] == b'_') {
                    s -= 1;
                }
                if s < e {
                    return text[s..e].to_string();
                }
            }
            _ => {}
        }
    }
    String::new()
}

fn files(dir: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    v.sort();
    v
}

/// Every shipped scene file and every shipped sweep file.
fn shipped() -> (Vec<PathBuf>, Vec<PathBuf>) {
    let (mut scenes, mut sweeps) = (vec![], vec![]);
    for d in [
        "scenes",
        "scenes/intruder",
        "scenes/scaling",
        "scenes/sweeps",
        "scenes/tests",
    ] {
        for f in files(d) {
            let t = std::fs::read_to_string(&f).unwrap();
            let body: String = t
                .lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .collect::<Vec<_>>()
                .join("\n");
            if body.trim_start().starts_with("Sweep") {
                sweeps.push(f);
            } else {
                scenes.push(f);
            }
        }
    }
    (scenes, sweeps)
}

/// What went wrong with one variant, if anything.
fn judge(
    file: &Path,
    field: &str,
    value: &str,
    outcome: std::thread::Result<Result<Vec<f64>, (bool, String)>>,
) -> Option<String> {
    let tag = format!("{} `{field}` = {value}", file.display());
    match outcome {
        Err(_) => Some(format!("{tag}: panicked")),
        Ok(Err((spanned, msg))) => {
            (!spanned).then(|| format!("{tag}: refused without a span: {msg}"))
        }
        Ok(Ok(floats)) => {
            if let Some(v) = floats.iter().find(|v| !v.is_finite()) {
                return Some(format!("{tag}: accepted, with the non-finite value {v}"));
            }
            match value {
                "0" if !ZERO_OK.contains(&field) => Some(format!("{tag}: 0 accepted")),
                "-1" if !NEGATIVE_OK.contains(&field) => Some(format!("{tag}: -1 accepted")),
                "0" | "-1" => None,
                _ => Some(format!("{tag}: accepted")),
            }
        }
    }
}

/// `(file, field, value, patched text)` for every literal of `file` and every value.
fn variants(file: &Path) -> Vec<(PathBuf, String, &'static str, String)> {
    let text = std::fs::read_to_string(file).unwrap();
    let nums = numbers(&text);
    assert!(
        nums.len() >= 3,
        "{}: only {} numbers found",
        file.display(),
        nums.len()
    );
    let mut out = vec![];
    for (s, e) in nums {
        let field = field_of(&text, s);
        for v in VALUES {
            let t = format!("{}{v}{}", &text[..s], &text[e..]);
            out.push((file.to_path_buf(), field.clone(), *v, t));
        }
    }
    out
}

#[test]
fn every_number_of_every_shipped_scene_is_validated() {
    let (scenes, _) = shipped();
    assert!(scenes.len() >= 20, "only {} scenes", scenes.len());
    let all: Vec<_> = scenes.iter().flat_map(|f| variants(f)).collect();
    assert!(all.len() > 2000, "only {} variants", all.len());
    let failures: Vec<String> = all
        .par_iter()
        .filter_map(|(file, field, value, text)| {
            let outcome = std::panic::catch_unwind(|| match load_text(file, text.clone()) {
                Ok((s, _, _)) => Ok(finite::floats(&s).into_iter().map(|(_, v)| v).collect()),
                Err(e) => Err((e.span.is_some(), e.message)),
            });
            judge(file, field, value, outcome)
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} variants:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
}

#[test]
fn every_number_of_every_shipped_sweep_is_validated() {
    let (_, sweeps) = shipped();
    assert!(sweeps.len() >= 6, "only {} sweeps", sweeps.len());
    let dir = std::env::temp_dir().join(format!("granlift-numeric-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut all = vec![];
    for f in &sweeps {
        // the mutated copy lives in a temporary folder: point its base at the original
        let text = std::fs::read_to_string(f).unwrap();
        let base_line = text
            .lines()
            .find(|l| l.trim_start().starts_with("base:"))
            .expect("a base line");
        let rel = base_line.split('"').nth(1).expect("a quoted base");
        let abs = f.parent().unwrap().join(rel);
        for (file, field, value, t) in variants(f) {
            let t = t.replacen(
                &format!("\"{rel}\""),
                &format!("{:?}", abs.to_str().unwrap()),
                1,
            );
            all.push((file, field, value, t));
        }
    }
    let failures: Vec<String> = all
        .par_iter()
        .enumerate()
        .filter_map(|(k, (file, field, value, text))| {
            let path = dir.join(format!("v{k}.ron"));
            std::fs::write(&path, text).unwrap();
            let outcome = std::panic::catch_unwind(|| match load_inputs(&path, &[], false) {
                Ok((sw, base)) => {
                    let mut v: Vec<f64> =
                        finite::floats(&base).into_iter().map(|(_, x)| x).collect();
                    v.extend(
                        sw.d_over_dp
                            .iter()
                            .chain(&sw.rho_ratio)
                            .chain(&sw.theta_deg)
                            .chain(&sw.y0),
                    );
                    v.extend([
                        sw.develop,
                        sw.equilibrate,
                        sw.measure,
                        sw.reference_measure,
                        sw.k_s,
                    ]);
                    v.extend(sw.vdv_sigma);
                    Ok(v)
                }
                Err(e) => Err((e.span.is_some(), e.message)),
            });
            let _ = std::fs::remove_file(&path);
            judge(file, field, value, outcome)
        })
        .collect();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        failures.is_empty(),
        "{} of {} variants:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
}

#[test]
fn the_literal_finder_sees_numbers_not_names() {
    let t =
        "A(k_n: 6.41e4, x: -1e-5, // 3.0 in a comment\n name: \"d1.5\", Eq8(g: 2), y: [1, 2.5])";
    let found: Vec<&str> = numbers(t).into_iter().map(|(s, e)| &t[s..e]).collect();
    assert_eq!(found, ["6.41e4", "-1e-5", "2", "1", "2.5"]);
    let at = t.find("2.5").unwrap();
    assert_eq!(field_of(t, at), "y");
    assert_eq!(field_of(t, t.find("-1e-5").unwrap()), "x");
}
