//! Hertzian normal spring of Eq. (8), as written in the paper:
//!
//! F_n^el = k_n sqrt(δ_n / (4R*)) δ_n   [N],  k_n [N/m], δ_n [m], R* [m].
//!
//! With s = sqrt(δ_n/(4R*)) (dimensionless) this is k_n s δ_n = k_n/(2 sqrt(R*)) δ^(3/2).
//! LAMMPS' `pair_style granular ... hertz k'` computes F = k' sqrt(R* δ) δ, so for a pair with
//! fixed R* the same force needs k' = k_n/(2R*) [N/m²].

use super::params::PairParams;
use super::traits::Normal;

/// Eq. (8) elastic part.
#[derive(Debug, Clone, Copy)]
pub struct Hertz;

impl Normal for Hertz {
    const NEEDS_S: bool = true;
    #[inline(always)]
    fn elastic(p: &PairParams, delta: f64, s: f64) -> f64 {
        p.kn * s * delta
    }
}
