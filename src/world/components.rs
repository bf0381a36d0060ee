//! ECS components. Particles, glued spheres, walls and the intruder are hecs entities; the
//! step loop runs on dense arrays ([`crate::state::State`]) that are built from these
//! components and written back to them whenever an output reads the World.

use glam::DVec3;

/// Stable particle id (the same across reorders, checkpoints and outputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct ParticleId(pub u32);

/// Index into the species table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpeciesId(pub u8);

/// Centre [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Position(pub DVec3);

/// Velocity [m/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Velocity(pub DVec3);

/// Angular velocity [rad/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngularVelocity(pub DVec3);

/// Total force of the last evaluation [N].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Force(pub DVec3);

/// Radius [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Radius(pub f64);

/// Mass [kg] (glued spheres carry their material mass; they are never integrated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mass(pub f64);

/// Marker: a bed particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bed;

/// Marker: a glued (frozen) sphere; never integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Glued;

/// Marker: the intruder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Intruder;

/// A virtual spring on the y coordinate, F_s = −k_s (y − y0) e_y, and optionally a lane
/// spring in z, F_z = −k_z (z − z0) e_z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tether {
    /// Spring constant [N/m].
    pub k_s: f64,
    /// Anchor height [m].
    pub y0: f64,
    /// Lane spring constant [N/m]; 0: free in z.
    pub k_z: f64,
    /// Lane position [m]: the z of the intruder's site in the scene.
    pub z0: f64,
}

/// A flat wall: the plane y = `y`, particles above it if `up`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    pub y: f64,
    pub up: bool,
}

/// Output type code (LAMMPS `type` column and VTK `type`): 1 bed, 2 glued, 3 intruder,
/// 4 other mobile.
pub fn type_code(bed: bool, glued: bool, intruder: bool) -> u8 {
    if intruder {
        3
    } else if glued {
        2
    } else if bed {
        1
    } else {
        4
    }
}
