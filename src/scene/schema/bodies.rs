//! The explicitly placed bodies: single mobile particles, glued (fixed) particles, the rough
//! base of glued spheres and the flat walls, each facing up (a floor) or down (a ceiling).

use serde::{Deserialize, Serialize};

/// One mobile particle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Particle {
    pub species: String,
    /// Centre [m].
    pub position: (f64, f64, f64),
    /// Velocity [m/s].
    #[serde(default)]
    pub velocity: (f64, f64, f64),
    /// Angular velocity [rad/s].
    #[serde(default)]
    pub omega: (f64, f64, f64),
}

/// One glued sphere: it never moves; contacts with it use the mobile partner's mass as m*.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Glued {
    pub species: String,
    /// Centre [m].
    pub position: (f64, f64, f64),
}

/// The rough base: glued spheres resting on the bottom plate at random, non-overlapping
/// positions (random sequential addition in the periodic x–z plane, from the scene seed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoughBase {
    /// Species of the glued base spheres.
    pub species: String,
    /// Area coverage: N π r_w² / (l_x l_z), in (0, 0.54] (random sequential addition jams
    /// at 0.547).
    pub coverage: f64,
    /// Height of the plate the spheres rest on [m] (their centres are at plate_y + r_w).
    #[serde(default)]
    pub plate_y: f64,
}

/// A flat wall: the plane y = `y`, pushing particles towards `facing`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// Height of the plane [m].
    pub y: f64,
    /// Side on which the particles are.
    pub facing: Facing,
}

/// Which side of a wall the particles live on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Facing {
    /// Particles above the wall (a floor).
    Up,
    /// Particles below the wall (a ceiling).
    Down,
}
