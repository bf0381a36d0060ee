//! Elastic-plastic spring-dashpot rolling resistance (LAMMPS `pair_style granular ... rolling
//! sds k_roll gamma_roll mu_roll`, `gran_sub_mod_rolling.cpp`; LIGGGHTS `rolling_friction
//! epsd`, Ai et al., Powder Technology 206, 269 (2011), model C):
//!
//! ξ_r ← rot(ξ_r, n) + v_r dt   (the rolling displacement [m], rotated into the tangent plane
//!                                keeping its length, as the tangential history),
//! F_r = −k_r ξ_r − γ_r v_r,      |F_r| ≤ μ_r |F_n|,
//!
//! k_r [N/m], γ_r [kg/s], μ_r [-], v_r = R* (ω_i − ω_j) × n [m/s] ([`super::rolling`]). When
//! the cap is hit F_r is scaled to μ_r |F_n| and ξ_r set so that −k_r ξ_r − γ_r v_r gives it
//! (LAMMPS; with ξ_r = 0 there the force is zero, as LAMMPS). Torques τ_i = R* n × F_r = −τ_j.
//!
//! The rolling displacement ξ_r is a second per-contact history: the lists hold it beside ξ
//! (`Lists::ss_rhist`, `extra_rhist`, `wall_rhist`, sized only for a law with it), carry it
//! across rebuilds, stash it by particle id and write it into checkpoints; it ends, like ξ,
//! when the contact opens. Scene: `rolling: Sds(k_r: .., gamma_r: .., mu_r: ..)`.

use super::field_checks::SlotIssues;
use super::kernel::rotate_into_plane;
use super::params::RollingParams;
use super::rolling::{Rolling, RollingSubModel};
use glam::DVec3;

/// The scene's fields: rolling stiffness `k_r` [N/m], dashpot `gamma_r` [kg/s], rolling
/// friction coefficient `mu_r` [-].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sds {
    pub k_r: f64,
    pub gamma_r: f64,
    pub mu_r: f64,
}

/// The kernel.
#[derive(Debug, Clone, Copy)]
pub struct SdsKernel;

impl RollingSubModel for Sds {
    type Kernel = SdsKernel;
    fn validate(&self, c: &mut SlotIssues) {
        c.non_negative("k_r", self.k_r, "the rolling stiffness k_r [N/m]");
        c.non_negative("gamma_r", self.gamma_r, "the rolling dashpot γ_r [kg/s]");
        c.non_negative("mu_r", self.mu_r, "the rolling friction coefficient μ_r");
    }
    fn mix(&self, rstar: f64, _mstar: f64) -> RollingParams {
        RollingParams {
            rstar,
            mu_r: self.mu_r,
            k_r: self.k_r,
            gamma_r: self.gamma_r,
        }
    }
}

/// F_r and the updated ξ_r at the normal `n`.
#[inline(always)]
pub fn sds_force(
    p: &RollingParams,
    n: DVec3,
    fn_abs: f64,
    vr: DVec3,
    hist: &mut DVec3,
    dt: f64,
) -> DVec3 {
    let frcrit = p.mu_r * fn_abs;
    let xi = rotate_into_plane(*hist, n) + vr * dt;
    let fr = -(xi * p.k_r) - vr * p.gamma_r;
    let m2 = fr.length_squared();
    let slide = m2 > frcrit * frcrit;
    let inv_m = 1.0 / m2.max(f64::MIN_POSITIVE).sqrt();
    let fr_cap = if xi.length_squared() > 0.0 {
        fr * (frcrit * inv_m)
    } else {
        DVec3::ZERO
    };
    let xi_cap = if p.k_r > 0.0 && xi.length_squared() > 0.0 {
        -(fr_cap + vr * p.gamma_r) * (1.0 / p.k_r)
    } else {
        xi
    };
    *hist = if slide { xi_cap } else { xi };
    if slide { fr_cap } else { fr }
}

impl Rolling for SdsKernel {
    const ON: bool = true;
    const HISTORY: bool = true;
    #[inline(always)]
    fn force(
        p: &RollingParams,
        n: DVec3,
        fn_abs: f64,
        vr: DVec3,
        hist: &mut DVec3,
        dt: f64,
    ) -> DVec3 {
        sds_force(p, n, fn_abs, vr, hist, dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> RollingParams {
        Sds {
            k_r: 50.0,
            gamma_r: 0.01,
            mu_r: 0.1,
        }
        .mix(0.00125, 1e-4)
    }

    #[test]
    fn in_the_spring_regime_the_force_is_minus_k_xi_minus_gamma_v_and_the_history_grows() {
        let p = params();
        let n = DVec3::Y;
        let vr = DVec3::new(1e-3, 0.0, 0.0);
        let mut h = DVec3::new(2e-6, 0.0, 0.0);
        let f = sds_force(&p, n, 1.0, vr, &mut h, 1e-5);
        // ξ = 2e-6 + 1e-3 · 1e-5 = 2.01e-6 m; F = −50 ξ − 0.01 v = −1.105e-4 N (≪ μ_r F_n)
        assert!((h.x - 2.01e-6).abs() < 1e-20, "ξ = {}", h.x);
        assert!(
            (f.x - (-50.0 * 2.01e-6 - 0.01 * 1e-3)).abs() < 1e-18,
            "F = {}",
            f.x
        );
        assert_eq!((f.y, f.z, h.y, h.z), (0.0, 0.0, 0.0, 0.0));
    }

    #[test]
    fn the_history_is_rotated_into_the_tangent_plane_keeping_its_length() {
        let p = params();
        let n = DVec3::new(0.0, 1.0, 1.0).normalize();
        let mut h = DVec3::new(1e-6, 1e-6, 0.0);
        let len = h.length();
        sds_force(&p, n, 1.0, DVec3::ZERO, &mut h, 1e-5);
        // to round-off: a few ulps of |ξ| ≈ 1.4e-6 m
        assert!(h.dot(n).abs() < 1e-15 * len, "ξ·n = {}", h.dot(n));
        assert!((h.length() - len).abs() < 1e-15 * len);
    }

    #[test]
    fn past_the_cap_the_force_is_mu_r_fn_and_the_history_reproduces_it() {
        let p = params();
        let (n, fn_abs) = (DVec3::Y, 2e-3);
        let vr = DVec3::new(0.0, 0.0, -2e-3);
        let mut h = DVec3::new(0.0, 0.0, -1e-3); // far past the cap: k ξ = 0.05 N ≫ μ_r F_n
        let f = sds_force(&p, n, fn_abs, vr, &mut h, 1e-5);
        let cap = 0.1 * fn_abs;
        assert!(
            (f.length() - cap).abs() < 1e-15 * cap.max(1.0),
            "|F| = {}",
            f.length()
        );
        // along −ξ (against the rolling): F_z > 0
        assert!(f.z > 0.0);
        // the stored ξ gives the capped force again with the same v_r
        let again = -(h * p.k_r) - vr * p.gamma_r;
        assert!((again - f).length() < 1e-15, "{again} vs {f}");
    }

    #[test]
    fn negative_coefficients_are_errors_at_their_fields() {
        let mut issues = vec![];
        Sds {
            k_r: -1.0,
            gamma_r: f64::NAN,
            mu_r: 0.1,
        }
        .validate(&mut SlotIssues::new(&mut issues, "rolling"));
        let paths: Vec<_> = issues.iter().map(|i| i.path.join(".")).collect();
        assert_eq!(paths, ["contact.rolling.k_r", "contact.rolling.gamma_r"]);
    }
}
