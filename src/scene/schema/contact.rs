//! The contact law, one sub-model per slot as in LAMMPS' `pair_style granular`: the elastic
//! normal force, its damping, the tangential (friction) model and the optional rolling
//! resistance. The models of each slot are listed in `contact::registry`, each
//! defined in its own file beside its kernel.

pub use crate::contact::registry::{DampingModel, NormalModel, RollingModel, TangentialModel};
use serde::{Deserialize, Serialize};

/// The contact law: one sub-model per slot, as in LAMMPS' `pair_style granular`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Elastic normal force.
    pub normal: NormalModel,
    /// Normal dissipation.
    pub damping: DampingModel,
    /// Tangential force (friction).
    pub tangential: TangentialModel,
    /// Rolling resistance (a torque against relative rolling); none unless given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rolling: Option<RollingModel>,
    /// If true the total normal force is clipped at zero, so it never turns attractive at the
    /// end of a contact (LIGGGHTS `limitForce`). Default false, as LIGGGHTS.
    #[serde(default)]
    pub limit_force: bool,
}
