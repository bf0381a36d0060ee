//! The registry of contact sub-models (as LAMMPS' `GranSubMod` list): one line per model,
//! `Variant { fields } => file::Model,` in its slot (or `Variant => file::Model,` without
//! fields). The line makes the model a scene option (`contact.<slot>: Variant(field: ..)`
//! in RON, with the doc comment above it), and wires its validation, its mixing and its
//! kernel into the dispatch [`super::with_law!`]. Adding a model: its file (schema struct,
//! `validate`, `mix`, kernel; `docs/architecture.md`, "Adding a contact model") and its line
//! here. Nothing else lists the models.

use super::damping::register_damping;
use super::normal::register_normal;
use super::rolling::register_rolling;
use super::tangential::register_tangential;

register_normal! {
    /// Eq. (8) as written: F = k_n sqrt(δ/(4R*)) δ. `k_n` [N/m].
    Hertz { k_n } => normal_hertz::HertzModel,
    /// Linear spring F = k_n δ. `k_n` [N/m].
    Hooke { k_n } => normal_hooke::HookeModel,
}

register_damping! {
    /// Eq. (8): F = −γ_n sqrt(m*) (δ/(4R*))^(1/4) u_n. `gamma_n` [(N/m)^(1/2)].
    Eq8 { gamma_n } => damping_eq8::Eq8Model,
    /// Damping chosen so a binary collision has restitution `e` at every speed: for Hertz
    /// γ_n = sqrt(5) |β| sqrt(k_n) with the Eq. (8) form, for Hooke the linear dashpot
    /// η_n = 2 |β| sqrt(m* k_n); β = ln e / sqrt(ln² e + π²).
    Restitution { e } => damping_restitution::RestitutionModel,
    /// No normal damping (elastic collisions).
    Undamped => damping_none::UndampedModel,
}

register_tangential! {
    /// Eq. (9) read as LIGGGHTS: F_t = −k_t sqrt(δ_n/(4R*)) ξ − γ_t sqrt(m*) (δ_n/(4R*))^(1/4) u_t,
    /// ξ the accumulated tangential displacement, |F_t| ≤ μ |F_n|.
    /// `k_t` [N/m], `gamma_t` [(N/m)^(1/2)], `mu` [-].
    Eq9History { k_t, gamma_t, mu } => tangential_eq9_history::Eq9HistoryModel,
    /// Linear history spring: F_t = −k_t ξ − η_t u_t, |F_t| ≤ μ |F_n|.
    /// `k_t` [N/m], `eta_t` [kg/s], `mu` [-].
    LinearHistory { k_t, eta_t, mu } => tangential_linear_history::LinearHistoryModel,
    /// No tangential force: no friction, no contact history, no torques.
    Frictionless => tangential_none::FrictionlessModel,
}

register_rolling! {
    /// Constant torque (LIGGGHTS `rolling_friction cdt`): |τ| = μ_r R* |F_n| against the
    /// rolling. `mu_r` [-].
    ConstantTorque { mu_r } => rolling_constant_torque::ConstantTorque,
    /// Elastic-plastic spring-dashpot (LAMMPS `rolling sds`, LIGGGHTS `epsd`): F_r =
    /// −k_r ξ_r − γ_r v_r, |F_r| ≤ μ_r |F_n|, ξ_r the accumulated rolling displacement.
    /// `k_r` [N/m], `gamma_r` [kg/s], `mu_r` [-].
    Sds { k_r, gamma_r, mu_r } => rolling_sds::Sds,
}
