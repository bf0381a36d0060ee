//! Frictionless contacts: no tangential force, no history, no torque.

use super::field_checks::SlotIssues;
use super::params::PairParams;
use super::rolling::{NoRolling, Rolling};
use super::tangential::TangentialSubModel;
use super::traits::Tangential;

/// The scene's model (`tangential: Frictionless`), without fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionlessModel;

impl TangentialSubModel for FrictionlessModel {
    type Kernel = Frictionless;
    fn validate(&self, _c: &mut SlotIssues) {}
    fn mix(&self, p: &mut PairParams, _rstar: f64, _mstar: f64) {
        (p.kt, p.ct, p.mu) = (0.0, 0.0, 0.0);
    }
}

/// No tangential force.
#[derive(Debug, Clone, Copy)]
pub struct Frictionless;

impl Tangential for Frictionless {
    const HISTORY: bool = false;
    type Rolled<R: Rolling> = NoRolling;
    const NEEDS_S: bool = false;
    #[inline(always)]
    fn coefficients(_p: &PairParams, _s: f64, _sqrt_s: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}
