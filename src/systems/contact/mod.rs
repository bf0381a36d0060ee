//! The contact law: one file per sub-model (normal, damping, tangential, rolling), the pure
//! kernel, the parameter structs and the resolved choice of models ([`law_spec`]). The
//! scene's choice is turned into one monomorphised law by [`with_law!`], the one place that
//! lists the kernels: `systems::contact_pass::evaluate` runs the force loop of that law over
//! the lists, `scene::derived` its binary collision. Nothing here depends on the scene, the
//! state or the lists (the pass, `systems::contact_pass`, does).

pub mod damping_eq8;
pub mod damping_linear;
pub mod damping_none;
pub mod kernel;
pub mod law_spec;
pub mod normal_hertz;
pub mod normal_hooke;
pub mod params;
pub mod rolling;
pub mod rolling_constant_torque;
pub mod rolling_sds;
pub mod tangential_eq9_history;
pub mod tangential_linear_history;
pub mod tangential_none;
pub mod traits;

/// `with_law!(spec, L => expr)`: `expr` with the type `L` bound to the monomorphised law of
/// `spec` (a [`law_spec::LawSpec`]): one [`traits::LawOf`] per combination of
/// the normal, damping and tangential kernels and the integrator, and with a rolling kernel
/// ([`rolling::dispatch_rolling!`]) for the tangential models with history under the common
/// step (what validation allows: rolling resistance compiles 12 more laws, not 36).
macro_rules! with_law {
    ($spec:expr, $l:ident => $e:expr) => {{
        use $crate::systems::contact::law_spec::NormalKind as NK;
        use $crate::systems::contact::{normal_hertz::Hertz, normal_hooke::Hooke};
        let spec: $crate::systems::contact::law_spec::LawSpec = $spec;
        match spec.normal {
            NK::Hertz => $crate::systems::contact::with_law!(@damping spec, Hertz, $l => $e),
            NK::Hooke => $crate::systems::contact::with_law!(@damping spec, Hooke, $l => $e),
        }
    }};
    (@damping $s:ident, $n:ty, $l:ident => $e:expr) => {{
        use $crate::systems::contact::law_spec::DampingKind as DK;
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
        use $crate::systems::contact::law_spec::TangentialKind as TK;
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
