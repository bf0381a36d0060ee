//! The contact law: one file per sub-model (normal, damping, tangential, rolling: schema,
//! validation, mixing and kernel), the slot files (`normal`, `damping`, `tangential`,
//! `rolling`: what a model provides), the one list of models ([`registry`]), the pure kernel,
//! the parameter structs and the resolved choice of models ([`law_spec`]). The scene's
//! choice is turned into one monomorphised law by [`with_law!`]:
//! `systems::contact_pass::evaluate` runs the force loop of that law over the lists,
//! `scene::derived` its binary collision. Nothing here depends on the scene's schema, the
//! state or the lists (the pass, `systems::contact_pass`, does); the models' validation
//! uses only `issue` and `limits`.

pub mod damping;
pub mod damping_eq8;
pub mod damping_linear;
pub mod damping_none;
pub mod damping_restitution;
pub mod field_checks;
pub mod kernel;
pub mod law_spec;
pub mod normal;
pub mod normal_hertz;
pub mod normal_hooke;
pub mod params;
pub mod registry;
pub mod rolling;
pub mod rolling_constant_torque;
pub mod rolling_sds;
pub mod tangential;
pub mod tangential_eq9_history;
pub mod tangential_linear_history;
pub mod tangential_none;
pub mod traits;

/// `with_law!(spec, L => expr)`: `expr` with the type `L` bound to the monomorphised law of
/// `spec` (a [`law_spec::LawSpec`]): one [`traits::LawOf`] per combination of the registered
/// normal, damping and tangential kernels and the integrator, and with a rolling kernel
/// (`dispatch_rolling!`) under the common step (validation allows rolling resistance with
/// the common step and friction only; [`traits::Tangential::Rolled`] maps it away for the
/// frictionless model, so no law that cannot run is compiled).
macro_rules! with_law {
    ($spec:expr, $l:ident => $e:expr) => {{
        use $crate::contact::registry::{
            RollingKind, dispatch_damping, dispatch_normal, dispatch_rolling, dispatch_tangential,
        };
        use $crate::contact::traits::{LawOf, Tangential};
        let spec: $crate::contact::law_spec::LawSpec = $spec;
        dispatch_normal!(spec.normal, N => dispatch_damping!(spec.damping, N, D => {
            dispatch_tangential!(spec.tangential, T => {
                if spec.rolling != RollingKind::None {
                    assert!(
                        !spec.sync && <T as Tangential>::HISTORY,
                        "validation allows rolling resistance with friction and the common step only"
                    );
                    dispatch_rolling!(spec.rolling, R => {
                        type $l = LawOf<N, D, T, false, <T as Tangential>::Rolled<R>>;
                        $e
                    })
                } else if spec.sync {
                    type $l = LawOf<N, D, T, true>;
                    $e
                } else {
                    type $l = LawOf<N, D, T, false>;
                    $e
                }
            })
        }))
    }};
}
pub(crate) use with_law;
