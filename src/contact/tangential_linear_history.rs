//! Linear history tangential spring: F_t = −k_t ξ − η_t u_t, |F_t| ≤ μ |F_n|,
//! k_t [N/m], η_t [kg/s], ξ [m] accumulated tangential displacement (see
//! [`super::tangential_eq9_history`] for the history rules, which are the same).

use super::field_checks::SlotIssues;
use super::params::PairParams;
use super::rolling::Rolling;
use super::tangential::TangentialSubModel;
use super::traits::Tangential;
use crate::limits::MAX_DAMPING;

/// The scene's fields, `tangential: LinearHistory(k_t: .., eta_t: .., mu: ..)`: k_t [N/m], η_t [kg/s], μ [-].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearHistoryModel {
    pub k_t: f64,
    pub eta_t: f64,
    pub mu: f64,
}

impl TangentialSubModel for LinearHistoryModel {
    type Kernel = LinearHistory;
    fn validate(&self, c: &mut SlotIssues) {
        c.k_t(self.k_t);
        c.non_negative_max(
            "eta_t",
            self.eta_t,
            "the tangential dashpot η_t [kg/s]",
            MAX_DAMPING,
            "kg/s",
        );
        c.mu(self.mu);
    }
    /// k_t, c_t = η_t, μ.
    fn mix(&self, p: &mut PairParams, _rstar: f64, _mstar: f64) {
        (p.kt, p.ct, p.mu) = (self.k_t, self.eta_t, self.mu);
    }
}

/// Constant-stiffness history spring.
#[derive(Debug, Clone, Copy)]
pub struct LinearHistory;

impl Tangential for LinearHistory {
    const HISTORY: bool = true;
    type Rolled<R: Rolling> = R;
    const NEEDS_S: bool = false;
    #[inline(always)]
    fn coefficients(p: &PairParams, _s: f64, _sqrt_s: f64) -> (f64, f64) {
        (p.kt, p.ct)
    }
}
