//! Validation of a sweep file: every number in its range, and every scene the sweep derives
//! from the base (the developing run, the references, each case) valid as a scene, each
//! problem pointed at the sweep field that causes it.

use crate::app::sweep::{Sweep, case_scene, cases, dev_scene, ref_scene};
use crate::limits::*;
use crate::scene::schema::Scene;
use crate::scene::validate::{Issue, Severity, validate};

fn err(path: &[&str], message: String) -> Issue {
    Issue {
        severity: Severity::Error,
        path: path.iter().map(|s| s.to_string()).collect(),
        message,
        help: None,
    }
}

/// Each value of a list in `r`, the list not empty (unless `may_be_empty`).
fn list(out: &mut Vec<Issue>, key: &str, xs: &[f64], what: &str, r: Range, may_be_empty: bool) {
    if xs.is_empty() && !may_be_empty {
        out.push(err(
            &[key],
            format!("{key} is empty; give at least one {what}"),
        ));
    }
    for (i, &x) in xs.iter().enumerate() {
        if !r.contains(x) {
            out.push(err(
                &[&format!("{key}[{i}]")],
                format!("{what} must be in {r}, found {}", Num(x)),
            ));
        }
    }
}

fn one(out: &mut Vec<Issue>, key: &str, x: f64, what: &str, r: Range) {
    if !r.contains(x) {
        out.push(err(
            &[key],
            format!("{what} must be in {r}, found {}", Num(x)),
        ));
    }
}

/// The sweep's own numbers.
pub fn check_numbers(sw: &Sweep) -> Vec<Issue> {
    let mut out = vec![];
    let o = &mut out;
    list(
        o,
        "d_over_dp",
        &sw.d_over_dp,
        "d_I/d_p",
        Range::positive(1e3, ""),
        false,
    );
    list(
        o,
        "rho_ratio",
        &sw.rho_ratio,
        "ρ_I/ρ_p",
        Range::positive(1e3, ""),
        false,
    );
    list(
        o,
        "theta_deg",
        &sw.theta_deg,
        "an inclination",
        Range::closed(-90.0, 90.0, "°"),
        true,
    );
    list(
        o,
        "y0",
        &sw.y0,
        "a tether height",
        Range::closed(-MAX_LENGTH, MAX_LENGTH, "m"),
        false,
    );
    if sw.seeds.is_empty() {
        o.push(err(
            &["seeds"],
            "seeds is empty; give at least one seed".into(),
        ));
    }
    one(
        o,
        "develop",
        sw.develop,
        "the development time",
        Range::positive(MAX_ANY, "s"),
    );
    one(
        o,
        "equilibrate",
        sw.equilibrate,
        "the equilibration time",
        Range::non_negative(MAX_ANY, "s"),
    );
    one(
        o,
        "measure",
        sw.measure,
        "the measured time",
        Range::positive(MAX_ANY, "s"),
    );
    one(
        o,
        "reference_measure",
        sw.reference_measure,
        "the reference's measured time",
        Range::positive(MAX_ANY, "s"),
    );
    one(
        o,
        "k_s",
        sw.k_s,
        "the tether stiffness",
        Range::non_negative(MAX_STIFFNESS, "N/m"),
    );
    list(
        o,
        "lane_k_z",
        &sw.lane_k_z,
        "a lane spring constant (0: free in z)",
        Range::non_negative(MAX_STIFFNESS, "N/m"),
        false,
    );
    if sw.probe_every == 0 {
        o.push(err(
            &["probe_every"],
            "a cadence must be at least 1 step, found 0".into(),
        ));
    }
    if let Some(s) = sw.vdv_sigma {
        one(
            o,
            "vdv_sigma",
            s,
            "the Saffman scale Σ",
            Range::positive(1e3, ""),
        );
    }
    out
}

/// The sweep field a problem of a derived scene comes from.
fn source_field(sw: &Sweep, path: &[String], case: Option<(usize, usize, usize)>) -> Vec<String> {
    let p = path.join(".");
    let idx = |key: &str, i: usize| vec![format!("{key}[{i}]")];
    match (p.as_str(), case) {
        (q, Some((d, _, _))) if q.starts_with("intruder.diameter") => idx("d_over_dp", d),
        (q, Some((_, r, _))) if q.starts_with("intruder.density") => idx("rho_ratio", r),
        (q, Some((_, _, y))) if q.starts_with("intruder.y0") => idx("y0", y),
        (q, Some(_)) if q.starts_with("intruder.k_s") => vec!["k_s".into()],
        (q, Some(_)) if q.starts_with("intruder.k_z") => vec!["lane_k_z".into()],
        (q, _) if q.starts_with("probes.point.reference_diameters") => vec!["d_over_dp".into()],
        (q, _) if q.starts_with("probes.point.y") || q.starts_with("probes.w_study.y") => {
            vec!["y0".into()]
        }
        (q, _) if q.starts_with("gravity.theta_deg") && !sw.theta_deg.is_empty() => {
            vec!["theta_deg".into()]
        }
        (q, _) if q.starts_with("time") || q.contains("start") => vec!["develop".into()],
        _ => vec!["base".into()],
    }
}

/// Every scene the sweep derives from `base`, validated; at most one issue per field and
/// message (a bad d_I would otherwise repeat for every seed and angle).
pub fn check_scenes(sw: &Sweep, base: &Scene) -> Vec<Issue> {
    let mut out: Vec<Issue> = vec![];
    let mut push = |label: String, issue: Issue, at: Vec<String>| {
        if issue.severity != Severity::Error {
            return;
        }
        let message = format!("{label}: {}: {}", issue.path.join("."), issue.message);
        if out
            .iter()
            .any(|o| o.path == at && o.message.ends_with(&issue.message))
        {
            return;
        }
        out.push(Issue {
            severity: Severity::Error,
            path: at,
            message,
            help: issue.help,
        });
    };
    let all = cases(sw, base);
    let mut seen: Vec<(f64, u64, f64)> = vec![];
    for c in &all {
        if seen
            .iter()
            .any(|&(t, s, y)| t == c.theta && s == c.seed && y == c.y0)
        {
            continue;
        }
        seen.push((c.theta, c.seed, c.y0));
        for (label, s) in [
            ("the developing run", dev_scene(sw, base, c.theta, c.seed)),
            (
                "the reference run",
                ref_scene(sw, base, c.theta, c.seed, c.y0),
            ),
        ] {
            for i in validate(&s) {
                let at = source_field(sw, &i.path, None);
                push(
                    format!("{label} (θ = {}°, y0 = {} m)", c.theta, c.y0),
                    i,
                    at,
                );
            }
        }
    }
    for c in &all {
        let pos = |xs: &[f64], v: f64| xs.iter().position(|&x| x == v).unwrap_or(0);
        let ix = (
            pos(&sw.d_over_dp, c.d),
            pos(&sw.rho_ratio, c.rho),
            pos(&sw.y0, c.y0),
        );
        for i in validate(&case_scene(sw, base, c)) {
            let at = source_field(sw, &i.path, Some(ix));
            push(format!("case {}", c.tag()), i, at);
        }
    }
    out
}
