//! Particle species: one diameter and one material density each, named by the bed, the
//! base, the explicit and the glued particles.

use serde::{Deserialize, Serialize};

/// A particle species: one size, one material density.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Species {
    /// Name used by `bed`, `base`, `particles` and `glued`.
    pub name: String,
    /// Diameter [m].
    pub diameter: f64,
    /// Material density ρ [kg/m³].
    pub density: f64,
}
