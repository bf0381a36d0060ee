//! The checks a contact sub-model's `validate` runs on its own fields, each error at
//! `contact.<slot>.<field>`, with the same messages and ranges ([`crate::limits`]) as
//! the rest of the scene's validation.

use crate::issue::{Issue, Severity};
use crate::limits::{MAX_MU, MAX_STIFFNESS, Num, Range, non_negative_error, positive_error};

/// The issues of one slot (`normal`, `damping`, `tangential`, `rolling`) of `contact`.
pub struct SlotIssues<'a> {
    issues: &'a mut Vec<Issue>,
    slot: &'static str,
}

impl<'a> SlotIssues<'a> {
    /// Errors of `contact.<slot>` go into `issues`.
    pub fn new(issues: &'a mut Vec<Issue>, slot: &'static str) -> Self {
        SlotIssues { issues, slot }
    }

    /// An error at `contact.<slot>.<field>` (at `contact.<slot>` without a field).
    pub fn err(&mut self, field: Option<&str>, message: impl Into<String>, help: Option<String>) {
        let mut path = vec!["contact".to_string(), self.slot.to_string()];
        path.extend(field.map(str::to_string));
        self.issues.push(Issue {
            severity: Severity::Error,
            path,
            message: message.into(),
            help,
        });
    }

    /// `v` finite and in `(0, hi]`.
    pub fn positive_max(&mut self, field: &str, v: f64, what: &str, hi: f64, unit: &'static str) {
        if let Some(m) = positive_error(v, what, hi, unit) {
            self.err(Some(field), m, None);
        }
    }

    /// `v` finite and in `[0, hi]`.
    pub fn non_negative_max(
        &mut self,
        field: &str,
        v: f64,
        what: &str,
        hi: f64,
        unit: &'static str,
    ) {
        if let Some(m) = non_negative_error(v, what, hi, unit) {
            self.err(Some(field), m, None);
        }
    }

    /// `v` finite and ≥ 0 (no upper bound of its own; the scene's catch-all bounds it).
    pub fn non_negative(&mut self, field: &str, v: f64, what: &str) {
        if !(v.is_finite() && v >= 0.0) {
            self.err(
                Some(field),
                format!("{what} must be a finite number ≥ 0, found {v}"),
                None,
            );
        }
    }

    /// The normal stiffness `k_n` [N/m] of a spring model, in `(0, MAX_STIFFNESS]`.
    pub fn k_n(&mut self, k_n: f64) {
        self.positive_max(
            "k_n",
            k_n,
            "the normal stiffness k_n [N/m]",
            MAX_STIFFNESS,
            "N/m",
        );
    }

    /// The tangential stiffness `k_t` [N/m] of a history model, in `[0, MAX_STIFFNESS]`.
    pub fn k_t(&mut self, k_t: f64) {
        self.non_negative_max(
            "k_t",
            k_t,
            "the tangential stiffness k_t [N/m]",
            MAX_STIFFNESS,
            "N/m",
        );
    }

    /// A Coulomb friction coefficient `mu` in `[0, MAX_MU]`.
    pub fn mu(&mut self, mu: f64) {
        if !Range::non_negative(MAX_MU, "").contains(mu) {
            self.err(
                Some("mu"),
                format!(
                    "the friction coefficient μ must be ≥ 0, found {}; allowed: [0, {MAX_MU}]",
                    Num(mu)
                ),
                Some("use `tangential: Frictionless` for no friction".into()),
            );
        }
    }
}
