//! Which kernels a scene runs, resolved from its contact options by `scene::resolve`: the
//! model of each slot ([`super::registry`]) and the integrator's step, the keys of the
//! dispatch [`super::with_law!`].

use super::registry::{DampingKind, NormalKind, RollingKind, TangentialKind};

/// Which kernel a scene runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LawSpec {
    pub normal: NormalKind,
    /// The damping model (its kernel also depends on the normal one: `Restitution`).
    pub damping: DampingKind,
    pub tangential: TangentialKind,
    pub sync: bool,
    /// Rolling resistance ([`RollingKind::None`] without).
    pub rolling: RollingKind,
}

impl LawSpec {
    /// Whether contacts keep a tangential history (a friction model with history).
    pub fn history(&self) -> bool {
        self.tangential.history()
    }

    /// Whether contacts keep a rolling history too (a rolling model with one).
    pub fn roll_history(&self) -> bool {
        self.rolling.history()
    }
}
