//! Hertzian normal spring of Eq. (8), as written in the paper:
//!
//! F_n^el = k_n sqrt(δ_n / (4R*)) δ_n   [N],  k_n [N/m], δ_n [m], R* [m].
//!
//! With s = sqrt(δ_n/(4R*)) (dimensionless) this is k_n s δ_n = k_n/(2 sqrt(R*)) δ^(3/2).
//! LAMMPS' `pair_style granular ... hertz k'` computes F = k' sqrt(R* δ) δ, so for a pair with
//! fixed R* the same force needs k' = k_n/(2R*) [N/m²].

use super::damping_eq8::Eq8Damping;
use super::field_checks::SlotIssues;
use super::normal::NormalSubModel;
use super::params::PairParams;
use super::traits::Normal;

/// The scene's fields (`normal: Hertz(k_n: ..)`): the stiffness `k_n` [N/m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzModel {
    pub k_n: f64,
}

impl NormalSubModel for HertzModel {
    type Kernel = Hertz;
    fn validate(&self, c: &mut SlotIssues) {
        c.k_n(self.k_n);
    }
    fn mix(&self, p: &mut PairParams, _rstar: f64, _mstar: f64) {
        p.kn = self.k_n;
    }
    /// γ_n sqrt(m*) with γ_n = sqrt(5) |β| sqrt(k_n), the Eq. (8) form (its restitution is
    /// the same at every speed, [`super::damping_eq8`]).
    fn restitution_dashpot(&self, beta_abs: f64, mstar: f64) -> f64 {
        5f64.sqrt() * beta_abs * self.k_n.sqrt() * mstar.sqrt()
    }
}

/// Eq. (8) elastic part.
#[derive(Debug, Clone, Copy)]
pub struct Hertz;

impl Normal for Hertz {
    const NEEDS_S: bool = true;
    type RestitutionDamping = Eq8Damping;
    /// (m*/k)^(2/5) v0^(-1/5) with k = k_n/(2 sqrt(R*)) (F = k δ^(3/2)): the Hertzian
    /// collision time is about 3.2 times this.
    fn time_scale(p: &PairParams, mstar: f64, v0: f64) -> f64 {
        let k = p.kn * p.inv_4rstar.sqrt();
        (mstar / k).powf(0.4) * v0.powf(-0.2)
    }
    #[inline(always)]
    fn elastic(p: &PairParams, delta: f64, s: f64) -> f64 {
        p.kn * s * delta
    }
}
