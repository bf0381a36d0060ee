//! Tangential force of Eq. (9), read as LIGGGHTS' `tangential_history` with the Hertzian
//! scaling by the *normal* overlap (the paper prints δ_t^(3/2), a misprint: no standard model
//! makes the tangential law Hertzian in the tangential displacement):
//!
//! F_t = −k_t sqrt(δ_n/(4R*)) ξ − γ_t sqrt(m*) (δ_n/(4R*))^(1/4) u_t,   |F_t| ≤ μ |F_n|,
//!
//! k_t [N/m], γ_t [(N/m)^(1/2)], ξ [m] the tangential displacement accumulated over the
//! contact (kept per contact, rotated into the current tangent plane each step, dropped when
//! the contact opens), u_t [m/s] the tangential velocity of the contact point. When the cap
//! is hit, ξ is rescaled so that the spring and dashpot give exactly the capped force
//! (as LAMMPS' `pair_style granular`). The history update itself is in
//! [`super::kernel`], shared by all history models.

use super::params::PairParams;
use super::traits::Tangential;

/// Eq. (9) history spring and dashpot scaled with the normal overlap.
#[derive(Debug, Clone, Copy)]
pub struct Eq9History;

impl Tangential for Eq9History {
    const HISTORY: bool = true;
    const NEEDS_S: bool = true;
    #[inline(always)]
    fn coefficients(p: &PairParams, s: f64, sqrt_s: f64) -> (f64, f64) {
        (p.kt * s, p.ct * sqrt_s)
    }
}
