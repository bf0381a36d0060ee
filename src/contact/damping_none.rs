//! No normal damping: elastic collisions (restitution 1).

use super::damping::DampingSubModel;
use super::field_checks::SlotIssues;
use super::params::PairParams;
use super::registry::NormalModel;
use super::traits::{Damping, Normal};

/// The scene's model (`damping: Undamped`), without fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UndampedModel;

impl DampingSubModel for UndampedModel {
    type Kernel<N: Normal> = NoDamping;
    fn validate(&self, _c: &mut SlotIssues) {}
    fn mix(&self, _normal: &NormalModel, p: &mut PairParams, _rstar: f64, _mstar: f64) {
        p.cn = 0.0;
    }
}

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
