//! The one validation pass over a parsed scene: physical sense, fit in the box, stability.
//! Each issue carries the path of the offending field (to point at its line), what is wrong
//! and, where there is one, the fix.
//!
//! The pass in order: `ranges.rs` (every field's own range, one by one; an error there stops
//! the pass, the derived checks need sane numbers), then `fit.rs` (what fits in the box: the
//! packing, the intruder and its lattice (`lattice.rs`), the probe heights) and `stability.rs`
//! (the time step against the contact time of the stiffest pair). `checker.rs` collects the
//! issues and holds the range helpers they share.

mod checker;
mod fit;
mod lattice;
mod ranges;
mod stability;

use crate::scene::schema::*;
use checker::Checker;
use fit::check_fit;
use ranges::check_basic;
use stability::check_time;

pub use crate::issue::{Issue, Severity};

/// Validate a scene. Returns every problem found (errors and warnings).
pub fn validate(scene: &Scene) -> Vec<Issue> {
    let mut c = Checker { issues: vec![] };
    check_basic(scene, &mut c);
    if c.issues.iter().any(|i| i.severity == Severity::Error) {
        // derived checks below need sane basic numbers
        return c.issues;
    }
    check_fit(scene, &mut c);
    check_time(scene, &mut c);
    c.issues
}
