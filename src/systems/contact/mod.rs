//! Contacts: one file per sub-model (normal, damping, tangential, rolling), the pure kernel,
//! and the contact pass that runs the lists (`forces.rs` and its parts). The scene's choice of
//! models is turned into one monomorphised law by [`with_law!`], the one place that lists
//! the kernels: [`evaluate`] runs the force loop of that law, `scene::derived` its binary
//! collision.

mod batch;
mod batch_assembly;
pub mod bench_timer;
pub mod damping_eq8;
pub mod damping_linear;
pub mod damping_none;
pub mod forces;
mod glued_and_walls;
pub mod kernel;
pub mod normal_hertz;
pub mod normal_hooke;
pub mod params;
mod pass_data;
pub mod prefetch;
pub mod rolling;
pub mod rolling_constant_torque;
pub mod rolling_sds;
pub mod scan;
pub mod tangential_eq9_history;
pub mod tangential_linear_history;
pub mod tangential_none;
pub mod traits;
pub mod work;

use crate::scene::resolve::{LawSpec, Model};
use crate::state::State;
use crate::systems::broadphase::Lists;
use forces::ForceWork;

/// `with_law!(spec, L => expr)`: `expr` with the type `L` bound to the monomorphised law of
/// `spec` (a [`crate::scene::resolve::LawSpec`]): one [`traits::LawOf`] per combination of
/// the normal, damping and tangential kernels and the integrator, and with a rolling kernel
/// ([`rolling::dispatch_rolling!`]) for the tangential models with history under the common
/// step (what validation allows: rolling resistance compiles 12 more laws, not 36).
macro_rules! with_law {
    ($spec:expr, $l:ident => $e:expr) => {{
        use $crate::scene::resolve::NormalKind as NK;
        use $crate::systems::contact::{normal_hertz::Hertz, normal_hooke::Hooke};
        let spec: $crate::scene::resolve::LawSpec = $spec;
        match spec.normal {
            NK::Hertz => $crate::systems::contact::with_law!(@damping spec, Hertz, $l => $e),
            NK::Hooke => $crate::systems::contact::with_law!(@damping spec, Hooke, $l => $e),
        }
    }};
    (@damping $s:ident, $n:ty, $l:ident => $e:expr) => {{
        use $crate::scene::resolve::DampingKind as DK;
        use $crate::systems::contact::damping_eq8::Eq8Damping;
        use $crate::systems::contact::damping_linear::LinearDamping;
        use $crate::systems::contact::damping_none::NoDamping;
        match $s.damping {
            DK::Eq8 => $crate::systems::contact::with_law!(@tangential $s, $n, Eq8Damping, $l => $e),
            DK::Linear => $crate::systems::contact::with_law!(@tangential $s, $n, LinearDamping, $l => $e),
            DK::None => $crate::systems::contact::with_law!(@tangential $s, $n, NoDamping, $l => $e),
        }
    }};
    (@tangential $s:ident, $n:ty, $d:ty, $l:ident => $e:expr) => {{
        use $crate::scene::resolve::TangentialKind as TK;
        use $crate::systems::contact::tangential_eq9_history::Eq9History;
        use $crate::systems::contact::tangential_linear_history::LinearHistory;
        use $crate::systems::contact::tangential_none::Frictionless;
        match $s.tangential {
            TK::Eq9 => $crate::systems::contact::with_law!(@rolling $s, $n, $d, Eq9History, $l => $e),
            TK::Linear => $crate::systems::contact::with_law!(@rolling $s, $n, $d, LinearHistory, $l => $e),
            TK::None => $crate::systems::contact::with_law!(@sync $s, $n, $d, Frictionless, $l => $e),
        }
    }};
    (@rolling $s:ident, $n:ty, $d:ty, $t:ty, $l:ident => $e:expr) => {{
        use $crate::systems::contact::rolling::*;
        if $s.rolling == RollingKind::None {
            $crate::systems::contact::with_law!(@sync $s, $n, $d, $t, $l => $e)
        } else {
            assert!(!$s.sync, "validation allows rolling resistance with the common step only");
            $crate::systems::contact::rolling::dispatch_rolling!($s.rolling, R => {
                type $l = $crate::systems::contact::traits::LawOf<$n, $d, $t, false, R>;
                $e
            })
        }
    }};
    (@sync $s:ident, $n:ty, $d:ty, $t:ty, $l:ident => $e:expr) => {{
        assert!(
            $s.rolling == $crate::systems::contact::rolling::RollingKind::None,
            "validation allows rolling resistance with friction only"
        );
        if $s.sync {
            type $l = $crate::systems::contact::traits::LawOf<$n, $d, $t, true>;
            $e
        } else {
            type $l = $crate::systems::contact::traits::LawOf<$n, $d, $t, false>;
            $e
        }
    }};
}
pub(crate) use with_law;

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
    with_law!(spec, L => forces::compute::<L>(st, lists, model, work, diag, end))
}
