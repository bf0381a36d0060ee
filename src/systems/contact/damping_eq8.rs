//! Normal damping of Eq. (8): F_n^d = −γ_n sqrt(m*) (δ_n/(4R*))^(1/4) u_n   [N],
//! γ_n [(N/m)^(1/2)], m* [kg], u_n = (v_c · n) [m/s] (negative while approaching, so the
//! damping adds repulsion during loading and removes it during unloading).
//!
//! The restitution of this law is the same at every impact speed and for every pair:
//! e = exp(−π z / sqrt(1 − z²)) with z = γ_n / sqrt(5 k_n) (e = 0.880034 for Table 1).

use super::params::PairParams;
use super::traits::Damping;

/// Eq. (8) dashpot, scaled by (δ/(4R*))^(1/4) = sqrt(s).
#[derive(Debug, Clone, Copy)]
pub struct Eq8Damping;

impl Damping for Eq8Damping {
    const NEEDS_S: bool = true;
    #[inline(always)]
    fn dashpot(p: &PairParams, _s: f64, sqrt_s: f64) -> f64 {
        p.cn * sqrt_s
    }
}
