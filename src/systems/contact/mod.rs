//! Contacts: one file per sub-model (normal, damping, tangential), the pure kernel, and the
//! contact system that runs the lists. The scene's choice of models is turned into one
//! monomorphised force loop by [`evaluate`].

pub mod damping_eq8;
pub mod damping_linear;
pub mod damping_none;
pub mod forces;
pub mod kernel;
pub mod normal_hertz;
pub mod normal_hooke;
pub mod params;
pub mod prefetch;
pub mod tangential_eq9_history;
pub mod tangential_linear_history;
pub mod tangential_none;
pub mod traits;

use crate::scene::resolve::{DampingKind, LawSpec, Model, NormalKind, TangentialKind};
use crate::state::State;
use crate::systems::broadphase::Lists;
use forces::ForceWork;
use traits::LawOf;

/// Evaluate all contacts with the law of `spec` (dispatch once per step to the
/// monomorphised loop of that law); with `end`, each block's end of step too, on its thread
/// ([`crate::systems::fused_end`]; not with `diag`).
pub fn evaluate(
    spec: LawSpec,
    st: &mut State,
    lists: &mut Lists,
    model: &Model,
    work: &mut ForceWork,
    diag: bool,
    end: Option<&crate::systems::fused_end::FusedEnd>,
) {
    use damping_eq8::Eq8Damping as DE;
    use damping_linear::LinearDamping as DL;
    use damping_none::NoDamping as DN;
    use normal_hertz::Hertz as NH;
    use normal_hooke::Hooke as NK;
    use tangential_eq9_history::Eq9History as TE;
    use tangential_linear_history::LinearHistory as TL;
    use tangential_none::Frictionless as TN;
    macro_rules! sync {
        ($n:ty, $d:ty, $t:ty) => {
            if spec.sync {
                forces::compute::<LawOf<$n, $d, $t, true>>(st, lists, model, work, diag, end)
            } else {
                forces::compute::<LawOf<$n, $d, $t, false>>(st, lists, model, work, diag, end)
            }
        };
    }
    macro_rules! tang {
        ($n:ty, $d:ty) => {
            match spec.tangential {
                TangentialKind::Eq9 => sync!($n, $d, TE),
                TangentialKind::Linear => sync!($n, $d, TL),
                TangentialKind::None => sync!($n, $d, TN),
            }
        };
    }
    macro_rules! damp {
        ($n:ty) => {
            match spec.damping {
                DampingKind::Eq8 => tang!($n, DE),
                DampingKind::Linear => tang!($n, DL),
                DampingKind::None => tang!($n, DN),
            }
        };
    }
    match spec.normal {
        NormalKind::Hertz => damp!(NH),
        NormalKind::Hooke => damp!(NK),
    }
}
