//! The contact slots (normal, damping, tangential here; rolling in [`super::rolling`]). Each model is a zero-sized type implementing one trait, so the
//! force loop is monomorphised per scene and the models cost nothing at run time.

use super::params::PairParams;
use super::rolling::{NoRolling, Rolling};

/// Elastic normal force.
pub trait Normal: Copy + Send + Sync + 'static {
    /// Whether the model needs s = sqrt(δ/(4R*)).
    const NEEDS_S: bool;
    /// Elastic normal force magnitude [N] (positive = repulsive).
    fn elastic(p: &PairParams, delta: f64, s: f64) -> f64;
}

/// Normal damping.
pub trait Damping: Copy + Send + Sync + 'static {
    /// Whether the model needs s (and sqrt(s)).
    const NEEDS_S: bool;
    /// Effective dashpot coefficient [kg/s]: F_n^d = −dashpot · u_n.
    fn dashpot(p: &PairParams, s: f64, sqrt_s: f64) -> f64;
}

/// Tangential force.
pub trait Tangential: Copy + Send + Sync + 'static {
    /// Whether a history ξ is kept per contact (false: no tangential force at all).
    const HISTORY: bool;
    /// Whether the model needs s (and sqrt(s)).
    const NEEDS_S: bool;
    /// Effective (stiffness [N/m], dashpot [kg/s]) at this overlap.
    fn coefficients(p: &PairParams, s: f64, sqrt_s: f64) -> (f64, f64);
}

/// A full contact law: one model per slot plus the integrator variant.
pub trait Law: Copy + Send + Sync + 'static {
    type N: Normal;
    type D: Damping;
    type T: Tangential;
    type R: Rolling;
    /// Synchronized (half-step) contact kinematics.
    const SYNC: bool;
    const NEEDS_S: bool = Self::N::NEEDS_S || Self::D::NEEDS_S || Self::T::NEEDS_S;
    const NEEDS_SQRT_S: bool = Self::D::NEEDS_S || Self::T::NEEDS_S;
}

/// The law made of `N`, `D`, `T` (and rolling resistance `R`, none by default) with the
/// synchronized step if `S`.
#[derive(Debug, Clone, Copy)]
pub struct LawOf<N, D, T, const S: bool, R = NoRolling>(std::marker::PhantomData<(N, D, T, R)>);

impl<N: Normal, D: Damping, T: Tangential, const S: bool, R: Rolling> Law for LawOf<N, D, T, S, R> {
    type N = N;
    type D = D;
    type T = T;
    type R = R;
    const SYNC: bool = S;
}
