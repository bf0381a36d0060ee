//! The box and gravity: the simulation domain (periodic in x and z, open at the top) and
//! the gravity vector of magnitude g inclined by the chute angle θ about z.

use serde::{Deserialize, Serialize};

/// The simulation box: periodic in x and z, open at the top (y).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Periodic length in x, the flow direction [m].
    pub lx: f64,
    /// Periodic length in z, the vorticity direction [m].
    pub lz: f64,
}

/// Gravity `g = |g| (sin θ, −cos θ, 0)` in the chute frame (x down the slope, y normal to it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gravity {
    /// Magnitude |g| [m/s²].
    #[serde(default = "default_g")]
    pub g: f64,
    /// Inclination θ of the chute [degrees].
    pub theta_deg: f64,
}

fn default_g() -> f64 {
    9.81
}
