//! Tangential force of Eq. (9), read as LIGGGHTS' `tangential_history` with the Hertzian
//! scaling by the *normal* overlap (the paper prints δ_t^(3/2), a misprint: no standard model
//! makes the tangential law Hertzian in the tangential displacement):
//!
//! F_t = −k_t sqrt(δ_n/(4R*)) ξ − γ_t sqrt(m*) (δ_n/(4R*))^(1/4) u_t,   |F_t| ≤ μ |F_n|,
//!
//! k_t [N/m], γ_t [(N/m)^(1/2)], ξ [m] the tangential displacement accumulated over the
//! contact (kept per contact, rotated into the current tangent plane each step, dropped when
//! the contact opens), u_t [m/s] the tangential velocity of the contact point. When the cap
//! is hit, ξ is rescaled so that the spring and dashpot give exactly the capped force
//! (as LAMMPS' `pair_style granular`). The history update itself is in
//! [`super::kernel`], shared by all history models.

use super::field_checks::SlotIssues;
use super::params::PairParams;
use super::rolling::Rolling;
use super::tangential::TangentialSubModel;
use super::traits::Tangential;
use crate::limits::MAX_DAMPING;

/// The scene's fields, `tangential: Eq9History(k_t: .., gamma_t: .., mu: ..)`: k_t [N/m], γ_t [(N/m)^(1/2)], μ [-].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eq9HistoryModel {
    pub k_t: f64,
    pub gamma_t: f64,
    pub mu: f64,
}

impl TangentialSubModel for Eq9HistoryModel {
    type Kernel = Eq9History;
    fn validate(&self, c: &mut SlotIssues) {
        c.k_t(self.k_t);
        c.non_negative_max(
            "gamma_t",
            self.gamma_t,
            "the tangential damping γ_t",
            MAX_DAMPING,
            "(N/m)^(1/2)",
        );
        c.mu(self.mu);
    }
    /// k_t, c_t = γ_t sqrt(m*), μ.
    fn mix(&self, p: &mut PairParams, _rstar: f64, mstar: f64) {
        (p.kt, p.ct, p.mu) = (self.k_t, self.gamma_t * mstar.sqrt(), self.mu);
    }
}

/// Eq. (9) history spring and dashpot scaled with the normal overlap.
#[derive(Debug, Clone, Copy)]
pub struct Eq9History;

impl Tangential for Eq9History {
    const HISTORY: bool = true;
    type Rolled<R: Rolling> = R;
    const NEEDS_S: bool = true;
    #[inline(always)]
    fn coefficients(p: &PairParams, s: f64, sqrt_s: f64) -> (f64, f64) {
        (p.kt * s, p.ct * sqrt_s)
    }
}
