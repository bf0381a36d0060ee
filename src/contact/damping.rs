//! The normal damping slot (`contact.damping` in a scene). Each model is one file holding its
//! scene schema, validation, mixing and kernel; it is registered by one line in
//! [`super::registry`], which generates the scene enum `DampingModel`, the kind
//! `DampingKind` and their dispatch `dispatch_damping!`. A model's kernel may depend on the
//! normal kernel (`Restitution` runs the dashpot of the spring's restitution-matched form).

use super::field_checks::SlotIssues;
use super::params::PairParams;
use super::registry::NormalModel;
use super::traits::{Damping, Normal};

/// What a damping model's file provides for the scene.
pub trait DampingSubModel {
    /// Its kernel with the normal kernel `N`.
    type Kernel<N: Normal>: Damping;
    /// Push an error per bad field (at `contact.damping.<field>`).
    fn validate(&self, c: &mut SlotIssues);
    /// Set its parameter (`cn`) of a pair of effective radius `rstar` [m] and mass `mstar`
    /// [kg] with the scene's normal model `normal`.
    fn mix(&self, normal: &NormalModel, p: &mut PairParams, rstar: f64, mstar: f64);
}

/// Generates, from one line per model (`Variant { fields } => file::Model,`, or
/// `Variant => file::Model,` for a model without fields, written `Variant` in RON), the scene
/// enum `DampingModel`, `DampingKind`, the validation, the mixing and the kernel dispatch
/// `dispatch_damping!(kind, N, D => expr)` (`N` the normal kernel already bound).
macro_rules! register_damping {
    ($($(#[$doc:meta])* $v:ident $({ $($f:ident),* })? => $file:ident :: $m:ident,)*) => {
        /// Normal damping models (`contact.damping`).
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub enum DampingModel {
            $($(#[$doc])* $v $({ $($f: f64),* })?,)*
        }

        /// Which damping model a law uses.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum DampingKind {
            $($v,)*
        }

        impl DampingModel {
            /// The model's kind.
            pub fn kind(&self) -> DampingKind {
                match self {
                    $(DampingModel::$v { .. } => DampingKind::$v,)*
                }
            }
            /// The model's errors, if any.
            pub fn validate(&self, c: &mut $crate::contact::field_checks::SlotIssues) {
                use $crate::contact::damping::DampingSubModel;
                match *self {
                    $(DampingModel::$v $({ $($f),* })? => $crate::contact::$file::$m { $($($f),*)? }.validate(c),)*
                }
            }
            /// Its parameter of a pair of effective radius `rstar` and mass `mstar`.
            pub fn mix(
                &self,
                normal: &$crate::contact::registry::NormalModel,
                p: &mut $crate::contact::params::PairParams,
                rstar: f64,
                mstar: f64,
            ) {
                use $crate::contact::damping::DampingSubModel;
                match *self {
                    $(DampingModel::$v $({ $($f),* })? => $crate::contact::$file::$m { $($($f),*)? }.mix(normal, p, rstar, mstar),)*
                }
            }
        }

        /// `dispatch_damping!(kind, N, D => expr)`: `expr` with the type `D` bound to the
        /// kernel of `kind` with the normal kernel `N`.
        macro_rules! dispatch_damping {
            ($kind:expr, $n:ty, $d:ident => $e:expr) => {
                match $kind {
                    $($crate::contact::registry::DampingKind::$v => {
                        type $d = <$crate::contact::$file::$m as $crate::contact::damping::DampingSubModel>::Kernel<$n>;
                        $e
                    })*
                }
            };
        }
        pub(crate) use dispatch_damping;
    };
}
pub(crate) use register_damping;
