//! The kernel traits of the contact slots (normal, damping, tangential here; rolling in
//! [`super::rolling`]) and the law they make up. Each kernel is a zero-sized type
//! implementing one trait, so the force loop is monomorphised per scene and the models cost
//! nothing at run time.

use super::params::PairParams;
use super::rolling::{NoRolling, Rolling};

/// Elastic normal force.
pub trait Normal: Copy + Send + Sync + 'static {
    /// Whether the model needs s = sqrt(δ/(4R*)).
    const NEEDS_S: bool;
    /// The damping kernel of `damping: Restitution(e)` with this spring: the dashpot form
    /// whose binary collisions have the same restitution at every impact speed.
    type RestitutionDamping: Damping;
    /// Elastic normal force magnitude [N] (positive = repulsive).
    fn elastic(p: &PairParams, delta: f64, s: f64) -> f64;
    /// The time scale [s] of a collision of reduced mass `mstar` [kg] at impact speed `v0`
    /// [m/s] (the step of `check`'s RK4 binary collision is this / 50,000).
    fn time_scale(p: &PairParams, mstar: f64, v0: f64) -> f64;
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
    /// The rolling kernel a law with this tangential model runs for the scene's rolling
    /// kernel `R`: `R` for the models with history, [`NoRolling`] for the frictionless one
    /// (validation refuses rolling resistance without friction; this keeps the dispatch
    /// from compiling laws that cannot run).
    type Rolled<R: Rolling>: Rolling;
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
