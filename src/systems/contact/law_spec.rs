//! Which kernels a scene runs, resolved from its contact options by `scene::resolve`: the
//! normal, damping, tangential and rolling models and the integrator's step, the keys of the
//! dispatch [`super::with_law!`].

use super::rolling::RollingKind;

/// The elastic normal model, resolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalKind {
    Hertz,
    Hooke,
}

/// The normal damping, resolved (`Restitution` becomes one of these).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DampingKind {
    /// γ sqrt(m*) (δ/4R*)^(1/4).
    Eq8,
    /// Constant dashpot.
    Linear,
    None,
}

/// The tangential model, resolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TangentialKind {
    Eq9,
    Linear,
    None,
}

/// Which kernel a scene runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LawSpec {
    pub normal: NormalKind,
    pub damping: DampingKind,
    pub tangential: TangentialKind,
    pub sync: bool,
    /// Rolling resistance ([`RollingKind::None`] without).
    pub rolling: RollingKind,
}
