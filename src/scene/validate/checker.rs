//! The checker: it collects the issues of a scene in the order they are found, each with
//! the path of its field, and holds the range checks that the passes share (positive and
//! bounded, within a range, a cadence, a start time, a species that exists, an angle within
//! ±90°, a vector's components, a friction coefficient).

use super::{Issue, Severity};
use crate::limits::*;
use crate::scene::schema::*;

pub(super) struct Checker {
    pub(super) issues: Vec<Issue>,
}

impl Checker {
    pub(super) fn push(
        &mut self,
        sev: Severity,
        path: &[&str],
        message: String,
        help: Option<String>,
    ) {
        self.issues.push(Issue {
            severity: sev,
            path: path.iter().map(|s| s.to_string()).collect(),
            message,
            help,
        });
    }
    pub(super) fn err(
        &mut self,
        path: &[&str],
        message: impl Into<String>,
        help: impl Into<Option<String>>,
    ) {
        self.push(Severity::Error, path, message.into(), help.into());
    }
    pub(super) fn warn(
        &mut self,
        path: &[&str],
        message: impl Into<String>,
        help: impl Into<Option<String>>,
    ) {
        self.push(Severity::Warning, path, message.into(), help.into());
    }
    /// `v` must be finite and > 0, at most `hi`.
    pub(super) fn positive(&mut self, path: &[&str], v: f64, what: &str) -> bool {
        self.positive_max(path, v, what, MAX_ANY, "")
    }
    pub(super) fn positive_max(
        &mut self,
        path: &[&str],
        v: f64,
        what: &str,
        hi: f64,
        unit: &'static str,
    ) -> bool {
        match positive_error(v, what, hi, unit) {
            Some(m) => {
                self.err(path, m, None);
                false
            }
            None => true,
        }
    }
    pub(super) fn non_negative_max(
        &mut self,
        path: &[&str],
        v: f64,
        what: &str,
        hi: f64,
        unit: &'static str,
    ) -> bool {
        match non_negative_error(v, what, hi, unit) {
            Some(m) => {
                self.err(path, m, None);
                false
            }
            None => true,
        }
    }
    /// `v` must lie in `r`.
    pub(super) fn within(&mut self, path: &[&str], v: f64, what: &str, r: Range) -> bool {
        if !r.contains(v) {
            let v = Num(v);
            self.err(path, format!("{what} must be in {r}, found {v}"), None);
            return false;
        }
        true
    }
    /// A cadence [steps] must be at least 1.
    pub(super) fn cadence(&mut self, path: &[&str], v: u64) {
        if v == 0 {
            self.err(
                path,
                "a cadence must be at least 1 step, found 0; allowed: 1 or more steps",
                None,
            );
        }
    }
    /// The start of an averaging window [s]: in [0, duration).
    pub(super) fn start(&mut self, path: &[&str], v: Option<f64>, duration: f64) {
        if let Some(t) = v {
            self.within(
                path,
                t,
                "the start of the averaging window [s]",
                Range::half_open(0.0, duration, "s (the run's duration)"),
            );
        }
    }
    pub(super) fn species_exists(
        &mut self,
        scene: &Scene,
        path: &[&str],
        name: &str,
    ) -> Option<usize> {
        let i = scene.species.iter().position(|s| s.name == name);
        if i.is_none() {
            let names: Vec<&str> = scene.species.iter().map(|s| s.name.as_str()).collect();
            let close = names
                .iter()
                .map(|n| (strsim::jaro_winkler(name, n), *n))
                .filter(|(s, _)| *s > 0.8)
                .max_by(|a, b| a.0.total_cmp(&b.0));
            let mut help = format!(
                "defined species: {}",
                names
                    .iter()
                    .map(|n| format!("\"{n}\""))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            if let Some((_, c)) = close {
                help = format!("did you mean \"{c}\"? {help}");
            }
            self.err(path, format!("unknown species \"{name}\""), Some(help));
        }
        i
    }
}

/// An inclination [°] within ±90°.
pub(super) fn check_angle(c: &mut Checker, path: &[&str], v: f64) {
    if !(v.is_finite() && v.abs() <= 90.0) {
        let v = Num(v);
        c.err(
            path,
            format!("the inclination must be within ±90°, found {v}; allowed: [-90, 90] °"),
            None,
        );
    }
}

/// Each component of a vector field finite and within ±`max`.
pub(super) fn vector(
    c: &mut Checker,
    key: &str,
    field: &str,
    v: (f64, f64, f64),
    max: f64,
    unit: &'static str,
) {
    for (i, x) in [v.0, v.1, v.2].into_iter().enumerate() {
        c.within(
            &[key, &format!("{field}[{i}]")],
            x,
            &format!("component {i} of `{field}`"),
            Range::closed(-max, max, unit),
        );
    }
}
