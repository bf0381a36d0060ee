//! Linear dashpot F_n^d = −η_n u_n   [N], η_n [kg/s]. With a Hooke spring and
//! η_n = 2|β| sqrt(m* k_n), β = ln e / sqrt(ln² e + π²), a binary collision has restitution e.

use super::params::PairParams;
use super::traits::Damping;

/// Constant dashpot.
#[derive(Debug, Clone, Copy)]
pub struct LinearDamping;

impl Damping for LinearDamping {
    const NEEDS_S: bool = false;
    #[inline(always)]
    fn dashpot(p: &PairParams, _s: f64, _sqrt_s: f64) -> f64 {
        p.cn
    }
}
