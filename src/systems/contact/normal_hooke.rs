//! Linear (Hooke) normal spring: F_n^el = k_n δ_n   [N], k_n [N/m].

use super::params::PairParams;
use super::traits::Normal;

/// Linear spring.
#[derive(Debug, Clone, Copy)]
pub struct Hooke;

impl Normal for Hooke {
    const NEEDS_S: bool = false;
    #[inline(always)]
    fn elastic(p: &PairParams, delta: f64, _s: f64) -> f64 {
        p.kn * delta
    }
}
