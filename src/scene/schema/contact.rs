//! The contact law, one sub-model per slot as in LAMMPS' `pair_style granular`: the elastic
//! normal force, its damping, the tangential (friction) model and the optional rolling
//! resistance ([`RollingModel`], defined beside its kernel).

use crate::systems::contact::rolling::RollingModel;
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

/// Elastic normal force models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum NormalModel {
    /// Eq. (8) as written: F = k_n sqrt(δ/(4R*)) δ. `k_n` [N/m].
    Hertz { k_n: f64 },
    /// Linear spring F = k_n δ. `k_n` [N/m].
    Hooke { k_n: f64 },
}

/// Normal damping models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum DampingModel {
    /// Eq. (8): F = −γ_n sqrt(m*) (δ/(4R*))^(1/4) u_n. `gamma_n` [(N/m)^(1/2)].
    Eq8 { gamma_n: f64 },
    /// Damping chosen so a binary collision has restitution `e` at every speed: for Hertz
    /// γ_n = sqrt(5) |β| sqrt(k_n) with the Eq. (8) form, for Hooke the linear dashpot
    /// η_n = 2 |β| sqrt(m* k_n); β = ln e / sqrt(ln² e + π²).
    Restitution { e: f64 },
    /// No normal damping (elastic collisions).
    Undamped,
}

/// Tangential (friction) models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum TangentialModel {
    /// Eq. (9) read as LIGGGHTS: F_t = −k_t sqrt(δ_n/(4R*)) ξ − γ_t sqrt(m*) (δ_n/(4R*))^(1/4) u_t,
    /// ξ the accumulated tangential displacement, |F_t| ≤ μ |F_n|.
    /// `k_t` [N/m], `gamma_t` [(N/m)^(1/2)], `mu` [-].
    Eq9History { k_t: f64, gamma_t: f64, mu: f64 },
    /// Linear history spring: F_t = −k_t ξ − η_t u_t, |F_t| ≤ μ |F_n|.
    /// `k_t` [N/m], `eta_t` [kg/s], `mu` [-].
    LinearHistory { k_t: f64, eta_t: f64, mu: f64 },
    /// No tangential force: no friction, no contact history, no torques.
    Frictionless,
}
