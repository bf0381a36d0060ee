//! The tangential (friction) slot (`contact.tangential` in a scene). Each model is one file
//! holding its scene schema, validation, mixing and kernel; it is registered by one line in
//! [`super::registry`], which generates the scene enum `TangentialModel`, the kind
//! `TangentialKind` and their dispatch `dispatch_tangential!`.

use super::field_checks::SlotIssues;
use super::params::PairParams;
use super::traits::Tangential;

/// What a tangential model's file provides for the scene.
pub trait TangentialSubModel {
    /// Its kernel.
    type Kernel: Tangential;
    /// Push an error per bad field (at `contact.tangential.<field>`).
    fn validate(&self, c: &mut SlotIssues);
    /// Set its parameters (`kt`, `ct`, `mu`) of a pair of effective radius `rstar` [m] and
    /// mass `mstar` [kg].
    fn mix(&self, p: &mut PairParams, rstar: f64, mstar: f64);
}

/// Generates, from one line per model (`Variant { fields } => file::Model,`, or
/// `Variant => file::Model,` for a model without fields), the scene enum `TangentialModel`,
/// `TangentialKind`, the validation, the mixing, whether the kernel keeps a history, and the
/// kernel dispatch `dispatch_tangential!(kind, T => expr)`.
macro_rules! register_tangential {
    ($($(#[$doc:meta])* $v:ident $({ $($f:ident),* })? => $file:ident :: $m:ident,)*) => {
        /// Tangential (friction) models (`contact.tangential`).
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub enum TangentialModel {
            $($(#[$doc])* $v $({ $($f: f64),* })?,)*
        }

        /// Which tangential kernel a law uses.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum TangentialKind {
            $($v,)*
        }

        impl TangentialModel {
            /// The model's kind.
            pub fn kind(&self) -> TangentialKind {
                match self {
                    $(TangentialModel::$v { .. } => TangentialKind::$v,)*
                }
            }
            /// The model's errors, if any.
            pub fn validate(&self, c: &mut $crate::contact::field_checks::SlotIssues) {
                use $crate::contact::tangential::TangentialSubModel;
                match *self {
                    $(TangentialModel::$v $({ $($f),* })? => $crate::contact::$file::$m { $($($f),*)? }.validate(c),)*
                }
            }
            /// Its parameters of a pair of effective radius `rstar` and mass `mstar`.
            pub fn mix(&self, p: &mut $crate::contact::params::PairParams, rstar: f64, mstar: f64) {
                use $crate::contact::tangential::TangentialSubModel;
                match *self {
                    $(TangentialModel::$v $({ $($f),* })? => $crate::contact::$file::$m { $($($f),*)? }.mix(p, rstar, mstar),)*
                }
            }
        }

        impl TangentialKind {
            /// Whether the kernel keeps a tangential history per contact (false: no
            /// tangential force, no torques).
            pub fn history(self) -> bool {
                use $crate::contact::{tangential::TangentialSubModel, traits::Tangential};
                match self {
                    $(TangentialKind::$v => <<$crate::contact::$file::$m as TangentialSubModel>::Kernel as Tangential>::HISTORY,)*
                }
            }
        }

        /// `dispatch_tangential!(kind, T => expr)`: `expr` with the type `T` bound to the
        /// kernel of `kind`.
        macro_rules! dispatch_tangential {
            ($kind:expr, $t:ident => $e:expr) => {
                match $kind {
                    $($crate::contact::registry::TangentialKind::$v => {
                        type $t = <$crate::contact::$file::$m as $crate::contact::tangential::TangentialSubModel>::Kernel;
                        $e
                    })*
                }
            };
        }
        pub(crate) use dispatch_tangential;
    };
}
pub(crate) use register_tangential;
