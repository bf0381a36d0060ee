//! No normal damping: elastic collisions (restitution 1).

use super::params::PairParams;
use super::traits::Damping;

/// No dashpot.
#[derive(Debug, Clone, Copy)]
pub struct NoDamping;

impl Damping for NoDamping {
    const NEEDS_S: bool = false;
    #[inline(always)]
    fn dashpot(_p: &PairParams, _s: f64, _sqrt_s: f64) -> f64 {
        0.0
    }
}
