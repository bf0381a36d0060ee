//! The rolling-resistance slot (`contact.rolling` in a scene, off unless given): a torque
//! that opposes the relative rolling of two touching spheres, as LAMMPS' `pair_style
//! granular ... rolling` (`gran_sub_mod_rolling.cpp`) and LIGGGHTS' `rolling_friction`.
//!
//! Kinematics (LAMMPS, after Wang et al., Particuology 23, 49 (2015), Eq. 31): with
//! n = (x_i − x_j)/|x_i − x_j| and the effective radius R* (R* = R_a against a wall), the
//! relative rolling velocity is v_r = R* (ω_i − ω_j) × n [m/s] (it lies in the tangent plane).
//! A model gives a rolling "force" F_r [N] from v_r, |F_n| and its history; the torques are
//! τ_i = R* n × F_r and τ_j = −τ_i [N m] (no force on the centres).
//!
//! Each model is one file holding its scene schema (the fields of its variant below), its
//! validation, its mixing into [`RollingParams`] and its kernel; it is registered by one line
//! in [`super::registry`], which generates the scene enum `RollingModel`, the kind
//! `RollingKind` and their dispatch `dispatch_rolling!`.

use super::field_checks::SlotIssues;
use super::params::RollingParams;
use glam::DVec3;

/// A rolling-resistance kernel (a zero-sized type, so the force loop is monomorphised).
pub trait Rolling: Copy + Send + Sync + 'static {
    /// Whether the law has a rolling torque at all (false: none is computed or added).
    const ON: bool;
    /// Whether the model keeps a rolling displacement per contact (the lists then hold a
    /// second history beside the tangential one, carried, stashed and checkpointed with
    /// it; unlike ξ it does not change sign when the pair is stored the other way round,
    /// since v_r = R* (ω_i − ω_j) × n is the same from either side).
    const HISTORY: bool;
    /// The rolling force F_r [N] from the pair's parameters, the normal n, |F_n| [N] (the
    /// total normal force), the rolling velocity v_r [m/s] and dt [s]; `hist` is the model's
    /// history (the accumulated rolling displacement [m]; untouched by a model without one).
    fn force(
        p: &RollingParams,
        n: DVec3,
        fn_abs: f64,
        vr: DVec3,
        hist: &mut DVec3,
        dt: f64,
    ) -> DVec3;
}

/// No rolling resistance (the default): no torque, nothing computed.
#[derive(Debug, Clone, Copy)]
pub struct NoRolling;

impl Rolling for NoRolling {
    const ON: bool = false;
    const HISTORY: bool = false;
    #[inline(always)]
    fn force(_: &RollingParams, _: DVec3, _: f64, _: DVec3, _: &mut DVec3, _: f64) -> DVec3 {
        DVec3::ZERO
    }
}

/// What a model's file provides for the scene: validation and mixing.
pub trait RollingSubModel {
    /// Its kernel.
    type Kernel: Rolling;
    /// Push an error per bad field (at `contact.rolling.<field>`).
    fn validate(&self, c: &mut SlotIssues);
    /// The parameters of a pair of effective radius `rstar` [m] and mass `mstar` [kg].
    fn mix(&self, rstar: f64, mstar: f64) -> RollingParams;
}

/// Generates, from one line per model (`Variant { fields } => file::Model,`, the model's
/// struct in `contact/file.rs`, with the same fields), the scene
/// enum `RollingModel` (variant `Variant(field: value, ..)` in RON), `RollingKind`, the
/// validation, the mixing and the kernel dispatch `dispatch_rolling!`.
macro_rules! register_rolling {
    ($($(#[$doc:meta])* $v:ident { $($f:ident),* } => $file:ident :: $m:ident,)*) => {
        /// The rolling-resistance model of a scene (`contact.rolling`; none if absent).
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub enum RollingModel {
            $($(#[$doc])* $v { $($f: f64),* },)*
        }

        /// Which rolling kernel a law uses.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub enum RollingKind {
            #[default]
            None,
            $($v,)*
        }

        impl RollingModel {
            /// The model's kind.
            pub fn kind(&self) -> RollingKind {
                match self {
                    $(RollingModel::$v { .. } => RollingKind::$v,)*
                }
            }
            /// The model's errors, if any.
            pub fn validate(&self, c: &mut $crate::contact::field_checks::SlotIssues) {
                use $crate::contact::rolling::RollingSubModel;
                match *self {
                    $(RollingModel::$v { $($f),* } => {
                        RollingSubModel::validate(&$crate::contact::$file::$m { $($f),* }, c)
                    })*
                }
            }
            /// The parameters of a pair of effective radius `rstar` and mass `mstar`.
            pub fn mix(&self, rstar: f64, mstar: f64) -> $crate::contact::params::RollingParams {
                use $crate::contact::rolling::RollingSubModel;
                match *self {
                    $(RollingModel::$v { $($f),* } => {
                        RollingSubModel::mix(&$crate::contact::$file::$m { $($f),* }, rstar, mstar)
                    })*
                }
            }
        }

        impl RollingKind {
            /// Whether the kernel keeps a rolling history per contact.
            pub fn history(self) -> bool {
                use $crate::contact::rolling::{Rolling, RollingSubModel};
                match self {
                    RollingKind::None => false,
                    $(RollingKind::$v => <<$crate::contact::$file::$m as RollingSubModel>::Kernel as Rolling>::HISTORY,)*
                }
            }
        }

        /// `dispatch_rolling!(kind, R => expr)`: `expr` with the type `R` bound to the
        /// kernel of `kind`.
        macro_rules! dispatch_rolling {
            ($kind:expr, $r:ident => $e:expr) => {
                match $kind {
                    $crate::contact::registry::RollingKind::None => {
                        type $r = $crate::contact::rolling::NoRolling;
                        $e
                    }
                    $($crate::contact::registry::RollingKind::$v => {
                        type $r = <$crate::contact::$file::$m as $crate::contact::rolling::RollingSubModel>::Kernel;
                        $e
                    })*
                }
            };
        }
        pub(crate) use dispatch_rolling;
    };
}
pub(crate) use register_rolling;
