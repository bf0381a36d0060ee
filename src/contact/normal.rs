//! The elastic normal slot (`contact.normal` in a scene). Each model is one file holding its
//! scene schema (a struct with the fields of its variant), its validation, its mixing into
//! [`PairParams`] and its kernel ([`Normal`]); it is registered by one line in
//! [`super::registry`], which generates the scene enum `NormalModel`, the kind `NormalKind`
//! and their dispatch `dispatch_normal!`.

use super::field_checks::SlotIssues;
use super::params::PairParams;
use super::traits::Normal;

/// What a normal model's file provides for the scene.
pub trait NormalSubModel {
    /// Its kernel.
    type Kernel: Normal;
    /// Push an error per bad field (at `contact.normal.<field>`).
    fn validate(&self, c: &mut SlotIssues);
    /// Set the model's parameters (`kn`) of a pair of effective radius `rstar` [m] and
    /// mass `mstar` [kg].
    fn mix(&self, p: &mut PairParams, rstar: f64, mstar: f64);
    /// The dashpot coefficient [kg/s or the kernel's unit] of the damping that gives a binary
    /// collision the restitution e = exp(β π / sqrt(1 − β²)) at every impact speed with
    /// this spring (`damping: Restitution(e)`; the kernel that uses it is
    /// [`Normal::RestitutionDamping`]); `beta_abs` = |β|, β = ln e / sqrt(ln² e + π²).
    fn restitution_dashpot(&self, beta_abs: f64, mstar: f64) -> f64;
}

/// Generates, from one line per model (`Variant { fields } => file::Model,`, the model's
/// struct in `contact/file.rs`, with the same fields), the scene enum `NormalModel`
/// (`Variant(field: value, ..)` in RON), `NormalKind`, the validation, the mixing and the
/// kernel dispatch `dispatch_normal!(kind, N => expr)`.
macro_rules! register_normal {
    ($($(#[$doc:meta])* $v:ident { $($f:ident),* } => $file:ident :: $m:ident,)*) => {
        /// Elastic normal force models (`contact.normal`).
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub enum NormalModel {
            $($(#[$doc])* $v { $($f: f64),* },)*
        }

        /// Which normal kernel a law uses.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum NormalKind {
            $($v,)*
        }

        impl NormalModel {
            /// The model's kind.
            pub fn kind(&self) -> NormalKind {
                match self {
                    $(NormalModel::$v { .. } => NormalKind::$v,)*
                }
            }
            /// The model's errors, if any.
            pub fn validate(&self, c: &mut $crate::contact::field_checks::SlotIssues) {
                use $crate::contact::normal::NormalSubModel;
                match *self {
                    $(NormalModel::$v { $($f),* } => $crate::contact::$file::$m { $($f),* }.validate(c),)*
                }
            }
            /// Its parameters of a pair of effective radius `rstar` and mass `mstar`.
            pub fn mix(&self, p: &mut $crate::contact::params::PairParams, rstar: f64, mstar: f64) {
                use $crate::contact::normal::NormalSubModel;
                match *self {
                    $(NormalModel::$v { $($f),* } => $crate::contact::$file::$m { $($f),* }.mix(p, rstar, mstar),)*
                }
            }
            /// [`NormalSubModel::restitution_dashpot`] of the model.
            pub fn restitution_dashpot(&self, beta_abs: f64, mstar: f64) -> f64 {
                use $crate::contact::normal::NormalSubModel;
                match *self {
                    $(NormalModel::$v { $($f),* } => $crate::contact::$file::$m { $($f),* }.restitution_dashpot(beta_abs, mstar),)*
                }
            }
        }

        /// `dispatch_normal!(kind, N => expr)`: `expr` with the type `N` bound to the kernel
        /// of `kind`.
        macro_rules! dispatch_normal {
            ($kind:expr, $n:ident => $e:expr) => {
                match $kind {
                    $($crate::contact::registry::NormalKind::$v => {
                        type $n = <$crate::contact::$file::$m as $crate::contact::normal::NormalSubModel>::Kernel;
                        $e
                    })*
                }
            };
        }
        pub(crate) use dispatch_normal;
    };
}
pub(crate) use register_normal;
