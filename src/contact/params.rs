//! The plain parameter struct the contact kernel reads, one per pair of species (and per
//! species against a wall), computed once from the scene by [`crate::scene::resolve`].

/// Per pair-type constants of the contact law, with the pair's R* and m* folded in.
///
/// R* = R_a R_b / (R_a + R_b) (R* = R_a against a flat wall), m* = m_a m_b / (m_a + m_b)
/// (m* = the mobile particle's mass against a glued sphere or a wall).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairParams {
    /// 1/(4R*) [1/m], for the Hertzian factor s = sqrt(δ/(4R*)).
    pub inv_4rstar: f64,
    /// Normal stiffness k_n [N/m].
    pub kn: f64,
    /// Normal dashpot: γ_n sqrt(m*) for Eq. (8) damping [kg/s · m^(-1/4)·m^(1/4)], or the
    /// linear dashpot η_n [kg/s].
    pub cn: f64,
    /// Tangential stiffness k_t [N/m].
    pub kt: f64,
    /// Tangential dashpot: γ_t sqrt(m*) for Eq. (9), or η_t [kg/s].
    pub ct: f64,
    /// Coulomb friction coefficient μ.
    pub mu: f64,
    /// Lower bound of the total normal force: 0 with `limit_force`, −∞ otherwise [N].
    pub fn_min: f64,
    /// Rolling resistance (all zero without it).
    pub roll: RollingParams,
}

/// Per pair-type constants of the rolling-resistance model ([`super::rolling`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RollingParams {
    /// Effective radius R* [m] (R_a against a wall): v_r = R* (ω_i − ω_j) × n, τ = R* n × F_r.
    pub rstar: f64,
    /// Rolling friction coefficient μ_r: |F_r| ≤ μ_r |F_n|.
    pub mu_r: f64,
    /// Rolling spring k_r [N/m] (spring-dashpot models).
    pub k_r: f64,
    /// Rolling dashpot γ_r [kg/s] (spring-dashpot models).
    pub gamma_r: f64,
}
