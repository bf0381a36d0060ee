//! Normal damping of Eq. (8): F_n^d = −γ_n sqrt(m*) (δ_n/(4R*))^(1/4) u_n   [N],
//! γ_n [(N/m)^(1/2)], m* [kg], u_n = (v_c · n) [m/s] (negative while approaching, so the
//! damping adds repulsion during loading and removes it during unloading).
//!
//! The restitution of this law is the same at every impact speed and for every pair:
//! e = exp(−π z / sqrt(1 − z²)) with z = γ_n / sqrt(5 k_n) (e = 0.880034 for Table 1).

use super::damping::DampingSubModel;
use super::field_checks::SlotIssues;
use super::params::PairParams;
use super::registry::NormalModel;
use super::traits::{Damping, Normal};
use crate::limits::MAX_DAMPING;

/// The scene's fields (`damping: Eq8(gamma_n: ..)`): γ_n [(N/m)^(1/2)].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eq8Model {
    pub gamma_n: f64,
}

impl DampingSubModel for Eq8Model {
    type Kernel<N: Normal> = Eq8Damping;
    fn validate(&self, c: &mut SlotIssues) {
        c.non_negative_max(
            "gamma_n",
            self.gamma_n,
            "the normal damping γ_n [(N/m)^(1/2)]",
            MAX_DAMPING,
            "(N/m)^(1/2)",
        );
    }
    /// c_n = γ_n sqrt(m*).
    fn mix(&self, _normal: &NormalModel, p: &mut PairParams, _rstar: f64, mstar: f64) {
        p.cn = self.gamma_n * mstar.sqrt();
    }
}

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
