//! Damping chosen so that a binary collision has the restitution `e` at every impact speed
//! (`damping: Restitution(e: ..)`): the dashpot of the normal spring's restitution-matched
//! form, β = ln e / sqrt(ln² e + π²):
//! - Hertz: the Eq. (8) dashpot with γ_n = sqrt(5) |β| sqrt(k_n) ([`super::damping_eq8`]);
//! - Hooke: the linear dashpot η_n = 2 |β| sqrt(m* k_n) [kg/s] ([`super::damping_linear`]).
//!
//! The kernel is the spring's [`Normal::RestitutionDamping`] and the coefficient its
//! [`super::normal::NormalSubModel::restitution_dashpot`], so a new normal model states its
//! own matched form. `check` prints the restitution the scene's kernel actually gives
//! (`scene::derived`, the RK4 binary collision).

use super::damping::DampingSubModel;
use super::field_checks::SlotIssues;
use super::params::PairParams;
use super::registry::NormalModel;
use super::traits::Normal;

/// The scene's fields: the restitution `e` in (0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestitutionModel {
    pub e: f64,
}

/// β = ln e / sqrt(ln² e + π²) (≤ 0).
pub fn beta_of_restitution(e: f64) -> f64 {
    let l = e.ln();
    l / (l * l + std::f64::consts::PI * std::f64::consts::PI).sqrt()
}

impl DampingSubModel for RestitutionModel {
    type Kernel<N: Normal> = N::RestitutionDamping;
    fn validate(&self, c: &mut SlotIssues) {
        let e = self.e;
        if !(e > 0.0 && e <= 1.0) {
            c.err(
                Some("e"),
                format!(
                    "the restitution e must be in (0, 1], found {}",
                    crate::limits::Num(e)
                ),
                Some(
                    "e = 1 is elastic; for no damping at all you may also write `damping: Undamped`"
                        .into(),
                ),
            );
        }
    }
    fn mix(&self, normal: &NormalModel, p: &mut PairParams, _rstar: f64, mstar: f64) {
        p.cn = normal.restitution_dashpot(beta_of_restitution(self.e).abs(), mstar);
    }
}
