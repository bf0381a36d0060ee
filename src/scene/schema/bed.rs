//! The bed: many mobile particles of one species generated as a loose packing (lattice
//! spacing, jitter and initial speeds), which then settles under gravity.

use serde::{Deserialize, Serialize};

/// A bed of many mobile particles, generated as a loose packing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bed {
    /// Species of the bed particles.
    pub species: String,
    /// Number of mobile bed particles.
    pub count: usize,
    /// How the initial loose packing is made.
    #[serde(default)]
    pub packing: Packing,
}

/// A loose, non-overlapping initial packing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Packing {
    /// Lattice spacing in bed diameters (> 1 + 2 jitter_d so that nothing overlaps).
    #[serde(default = "default_spacing")]
    pub spacing_d: f64,
    /// Random displacement of each lattice site, uniform in ±jitter_d diameters per axis.
    #[serde(default = "default_jitter")]
    pub jitter_d: f64,
    /// Height of the lowest lattice layer above the top of the base (or the plate) [m].
    /// Default: one bed diameter.
    #[serde(default)]
    pub gap: Option<f64>,
    /// Random initial speed, uniform in ±speed per component [m/s].
    #[serde(default = "default_speed")]
    pub speed: f64,
}

impl Default for Packing {
    fn default() -> Self {
        Packing {
            spacing_d: default_spacing(),
            jitter_d: default_jitter(),
            gap: None,
            speed: default_speed(),
        }
    }
}

fn default_spacing() -> f64 {
    1.1
}
fn default_jitter() -> f64 {
    0.04
}
fn default_speed() -> f64 {
    0.05
}
