//! Constant-torque rolling resistance (LIGGGHTS `rolling_friction cdt`, Ai et al., Powder
//! Technology 206, 269 (2011), model A): while the spheres roll relative to each other the
//! rolling force has the full magnitude μ_r |F_n| against the rolling velocity,
//!
//! F_r = −μ_r |F_n| v_r / |v_r|   [N],   so |τ| = μ_r R* |F_n|   [N m],
//!
//! and zero when v_r = 0. No history. A sphere (m, R) rolling on a plane under gravity g
//! decelerates at a = −(5/7) μ_r g (R* = R): m a = F_t, (2/5) m R² α = −F_t R − μ_r R m g with
//! a = R α. At rest it chatters: each step the torque flips with the sign of v_r, which
//! moves the sphere back and forth by less than μ_r g dt² (the closed-form test shows it).
//! Scene: `rolling: ConstantTorque(mu_r: 0.1)`.

use super::field_checks::SlotIssues;
use super::params::RollingParams;
use super::rolling::{Rolling, RollingSubModel};
use glam::DVec3;

/// The scene's fields: `mu_r`, the coefficient of rolling friction [-].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantTorque {
    pub mu_r: f64,
}

/// The kernel.
#[derive(Debug, Clone, Copy)]
pub struct ConstantTorqueKernel;

impl RollingSubModel for ConstantTorque {
    type Kernel = ConstantTorqueKernel;
    fn validate(&self, c: &mut SlotIssues) {
        c.non_negative("mu_r", self.mu_r, "the rolling friction coefficient μ_r");
    }
    fn mix(&self, rstar: f64, _mstar: f64) -> RollingParams {
        RollingParams {
            rstar,
            mu_r: self.mu_r,
            ..RollingParams::default()
        }
    }
}

impl Rolling for ConstantTorqueKernel {
    const ON: bool = true;
    const HISTORY: bool = false;
    #[inline(always)]
    fn force(p: &RollingParams, _: DVec3, fn_abs: f64, vr: DVec3, _: &mut DVec3, _: f64) -> DVec3 {
        let v2 = vr.length_squared();
        let scale = -p.mu_r * fn_abs / v2.max(f64::MIN_POSITIVE).sqrt();
        if v2 > 0.0 { vr * scale } else { DVec3::ZERO }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_force_has_the_full_magnitude_against_the_rolling_and_is_zero_at_rest() {
        let p = ConstantTorque { mu_r: 0.2 }.mix(0.0025, 1.0);
        let mut h = DVec3::ZERO;
        let vr = DVec3::new(3e-3, 0.0, -4e-3);
        let f = ConstantTorqueKernel::force(&p, DVec3::Y, 2.0, vr, &mut h, 1e-5);
        // |F_r| = μ_r |F_n| = 0.4 N, along −v_r (round-off of a few ulps)
        assert!((f.length() - 0.4).abs() < 1e-15);
        assert!((f + vr.normalize() * 0.4).length() < 1e-15);
        assert_eq!(
            ConstantTorqueKernel::force(&p, DVec3::Y, 2.0, DVec3::ZERO, &mut h, 1e-5),
            DVec3::ZERO
        );
        assert_eq!(h, DVec3::ZERO);
    }

    #[test]
    fn a_negative_or_non_finite_coefficient_is_an_error() {
        for mu_r in [-0.1, f64::NAN, f64::INFINITY] {
            let mut issues = vec![];
            ConstantTorque { mu_r }.validate(&mut SlotIssues::new(&mut issues, "rolling"));
            assert_eq!(issues.len(), 1);
            assert_eq!(issues[0].path, ["contact", "rolling", "mu_r"]);
        }
        let mut issues = vec![];
        ConstantTorque { mu_r: 0.0 }.validate(&mut SlotIssues::new(&mut issues, "rolling"));
        assert!(issues.is_empty());
    }
}
