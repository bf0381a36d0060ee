//! Linear history tangential spring: F_t = −k_t ξ − η_t u_t, |F_t| ≤ μ |F_n|,
//! k_t [N/m], η_t [kg/s], ξ [m] accumulated tangential displacement (see
//! [`super::tangential_eq9_history`] for the history rules, which are the same).

use super::params::PairParams;
use super::traits::Tangential;

/// Constant-stiffness history spring.
#[derive(Debug, Clone, Copy)]
pub struct LinearHistory;

impl Tangential for LinearHistory {
    const HISTORY: bool = true;
    const NEEDS_S: bool = false;
    #[inline(always)]
    fn coefficients(p: &PairParams, _s: f64, _sqrt_s: f64) -> (f64, f64) {
        (p.kt, p.ct)
    }
}
