//! Linear (Hooke) normal spring: F_n^el = k_n δ_n   [N], k_n [N/m].

use super::damping_linear::LinearDamping;
use super::field_checks::SlotIssues;
use super::normal::NormalSubModel;
use super::params::PairParams;
use super::traits::Normal;

/// The scene's fields (`normal: Hooke(k_n: ..)`): the stiffness `k_n` [N/m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HookeModel {
    pub k_n: f64,
}

impl NormalSubModel for HookeModel {
    type Kernel = Hooke;
    fn validate(&self, c: &mut SlotIssues) {
        c.k_n(self.k_n);
    }
    fn mix(&self, p: &mut PairParams, _rstar: f64, _mstar: f64) {
        p.kn = self.k_n;
    }
    /// The linear dashpot η_n = 2 |β| sqrt(m* k_n) [kg/s] ([`super::damping_linear`]).
    fn restitution_dashpot(&self, beta_abs: f64, mstar: f64) -> f64 {
        2.0 * beta_abs * (mstar * self.k_n).sqrt()
    }
}

/// Linear spring.
#[derive(Debug, Clone, Copy)]
pub struct Hooke;

impl Normal for Hooke {
    const NEEDS_S: bool = false;
    type RestitutionDamping = LinearDamping;
    /// sqrt(m*/k_n): the collision lasts π times this (undamped).
    fn time_scale(p: &PairParams, mstar: f64, _v0: f64) -> f64 {
        (mstar / p.kn).sqrt()
    }
    #[inline(always)]
    fn elastic(p: &PairParams, delta: f64, _s: f64) -> f64 {
        p.kn * delta
    }
}
