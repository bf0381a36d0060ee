//! The tethered intruder: a sphere whose height is held by a virtual spring
//! F_s = −k_s (y − y0) e_y, free in x and z (z too unless a lane spring holds it) and free
//! to rotate; optionally a lattice of nx × nz such intruders at the same y0.

use serde::{Deserialize, Serialize};

/// The intruder: a sphere whose height is held by a virtual spring F_s = −k_s (y − y0) e_y,
/// free in x and z (unless `k_z`) and free to rotate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Intruder {
    /// Diameter d_I [m].
    pub diameter: f64,
    /// Density ρ_I [kg/m³].
    pub density: f64,
    /// Spring anchor height y0 [m].
    pub y0: f64,
    /// Spring constant k_s [N/m].
    #[serde(default = "default_ks")]
    pub k_s: f64,
    /// Initial x [m] (default: box centre).
    #[serde(default)]
    pub x: Option<f64>,
    /// Initial z [m] (default: box centre).
    #[serde(default)]
    pub z: Option<f64>,
    /// Several identical tethered intruders at the same y0 on an nx × nz lattice (one per
    /// cell, centred on (x, z)); `None` is one intruder. Left out of the written form when
    /// absent, so that single-intruder scenes (and their hashes) are unchanged. See
    /// `scene/intruder_lattice.rs` and docs/statistics.md.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lattice: Option<IntruderLattice>,
    /// Lane spring k_z [N/m]: F_z = −k_z (z − z_0) e_z (minimum image across the periodic z
    /// boundary) holds each intruder to its lane z_0, the z of its site in this scene (its
    /// lattice site, or `z`; where a warm start inserts it; a run continued from a state that
    /// already holds the intruder is pulled back to that site), so that the
    /// intruders of a lattice cannot drift into one another; x and the rotation stay free.
    /// `None` (the paper's set-up): free in z. Left out of the written form when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_z: Option<f64>,
}

/// The intruder lattice: nx intruders along x (the flow), nz along z, spaced l_x/nx and
/// l_z/nz.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntruderLattice {
    pub nx: u32,
    pub nz: u32,
}

fn default_ks() -> f64 {
    80.0
}
