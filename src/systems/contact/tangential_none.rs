//! Frictionless contacts: no tangential force, no history, no torque.

use super::params::PairParams;
use super::traits::Tangential;

/// No tangential force.
#[derive(Debug, Clone, Copy)]
pub struct Frictionless;

impl Tangential for Frictionless {
    const HISTORY: bool = false;
    const NEEDS_S: bool = false;
    #[inline(always)]
    fn coefficients(_p: &PairParams, _s: f64, _sqrt_s: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}
