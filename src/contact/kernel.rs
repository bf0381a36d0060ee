//! The contact kernel: one pure function from a pair's geometry, relative motion and history
//! to the force on particle i, for any law of [`super::traits::Law`].
//!
//! Conventions (used by every caller: sphere–sphere, sphere–glued, sphere–wall):
//! - r = x_i − x_j (periodic image applied), n = r/|r| points from j to i, δ = R_i + R_j − |r|.
//! - Contact-point velocity of i relative to j:
//!   v_c = (v_i − v_j) − (R_i ω_i + R_j ω_j) × n, split into u_n = v_c·n and u_t = v_c − u_n n.
//! - Force on i: F = F_n n + F_t with F_n = F_el(δ) − c_n(δ) u_n (repulsive when positive,
//!   bounded below by `fn_min`), F_t = −k_t(δ) ξ − c_t(δ) u_t, |F_t| ≤ μ |F_n|.
//! - Torques: τ_i = (−R_i n) × F_t = −R_i (n × F_t), τ_j = −R_j (n × F_t); the kernel returns
//!   c = n × F_t and the caller scales it.
//!
//! History ξ (the tangential displacement of i relative to j): each step it is rotated into
//! the current tangent plane (projected and rescaled to keep its length), then ξ += u_t dt.
//! When |F_t| exceeds μ|F_n| the force is scaled to the cap and ξ is set so that
//! −k_t ξ − c_t u_t reproduces the capped force (LAMMPS `pair_style granular`).
//!
//! The synchronized variant (Vyas et al. 2025; `../shared/reference/three_particle_test.md`)
//! evaluates the kinematics at the half step: n_h from r − (dt/2)(v_i − v_j), u_n and u_t with
//! n_h, ξ rotated into the half-step plane, incremented, then rotated into the full-step plane
//! together with u_t; the forces act along the full-step normal n.

use super::params::PairParams;
use super::rolling::Rolling;
use super::traits::{Damping, Law, Normal, Tangential};
use glam::DVec3;

/// What the kernel gives back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairOut {
    /// Force on i [N] (the force on j is −f).
    pub f: DVec3,
    /// n × F_t [N]; torque on i is −R_i c, on j −R_j c.
    pub c: DVec3,
    /// Rolling-resistance torque on i, R* n × F_r [N m] (on j: −tr); zero, and never to be
    /// added, for a law without rolling resistance.
    pub tr: DVec3,
    /// Total normal force F_n [N] (for diagnostics).
    pub fn_: f64,
}

/// Rotate `xi` into the plane normal to `n`, keeping its length (branch-free: a zero
/// projection stays zero).
#[inline(always)]
pub fn rotate_into_plane(xi: DVec3, n: DVec3) -> DVec3 {
    let m2 = xi.length_squared();
    let p = xi - n * xi.dot(n);
    let p2 = p.length_squared();
    let scale = (m2 / p2.max(f64::MIN_POSITIVE)).sqrt();
    if p2 > 0.0 { p * scale } else { p }
}

/// The contact force between i and j.
///
/// `r` = x_i − x_j, `dist` = |r| (> 0), `delta` = R_i + R_j − dist (> 0), `dv` = v_i − v_j,
/// `rw` = R_i ω_i + R_j ω_j, `dw` = ω_i − ω_j (read only by laws with rolling resistance),
/// `hist` the pair's ξ (ignored by laws without history), `rhist` its rolling displacement
/// ξ_r (read and written only by a rolling model with history).
///
/// Written without data-dependent branches (selects only) so that the batched caller
/// vectorises it over contacts; every lane performs the same IEEE operations as a scalar
/// call, so batched and scalar results are bit-identical.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair_force<L: Law>(
    p: &PairParams,
    r: DVec3,
    dist: f64,
    delta: f64,
    dv: DVec3,
    rw: DVec3,
    dw: DVec3,
    hist: &mut DVec3,
    rhist: &mut DVec3,
    dt: f64,
) -> PairOut {
    let n = r * (1.0 / dist);
    let s = if L::NEEDS_S {
        (delta * p.inv_4rstar).sqrt()
    } else {
        0.0
    };
    let sqrt_s = if L::NEEDS_SQRT_S { s.sqrt() } else { 0.0 };
    // Kinematic normal: full step (common Verlet) or half step (synchronized).
    let nk = if L::SYNC {
        let rh = r - dv * (0.5 * dt);
        rh * (1.0 / rh.length())
    } else {
        n
    };
    let vc = dv - rw.cross(nk);
    let un = vc.dot(nk);
    let fel = <L::N as Normal>::elastic(p, delta, s);
    let fn_ = (fel - <L::D as Damping>::dashpot(p, s, sqrt_s) * un).max(p.fn_min);
    let mut f = n * fn_;
    let mut c = DVec3::ZERO;
    if <L::T as Tangential>::HISTORY {
        let (kt, ct) = <L::T as Tangential>::coefficients(p, s, sqrt_s);
        let ut_k = vc - nk * un;
        let mut xi = rotate_into_plane(*hist, nk) + ut_k * dt;
        let mut ut = ut_k;
        if L::SYNC {
            xi = rotate_into_plane(xi, n);
            ut = rotate_into_plane(ut_k, n);
        }
        let ft = -(xi * kt) - ut * ct;
        let fcrit = p.mu * fn_.abs();
        let ft2 = ft.length_squared();
        // Coulomb cap: scale F_t to μ|F_n| and set ξ so that −k_t ξ − c_t u_t gives it
        let slide = ft2 > fcrit * fcrit;
        let ft_cap = ft * (fcrit / ft2.max(f64::MIN_POSITIVE).sqrt());
        let xi_cap = if kt > 0.0 {
            -(ft_cap + ut * ct) * (1.0 / kt)
        } else {
            DVec3::ZERO
        };
        let ft = if slide { ft_cap } else { ft };
        *hist = if slide { xi_cap } else { xi };
        f += ft;
        c = n.cross(ft);
    }
    let mut tr = DVec3::ZERO;
    if <L::R as Rolling>::ON {
        // v_r = R* (ω_i − ω_j) × n; τ_i = R* n × F_r (`super::rolling`)
        let vr = dw.cross(n) * p.roll.rstar;
        let fr = <L::R as Rolling>::force(&p.roll, n, fn_.abs(), vr, rhist, dt);
        tr = n.cross(fr) * p.roll.rstar;
    }
    PairOut { f, c, tr, fn_ }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{
        damping_eq8::Eq8Damping, normal_hertz::Hertz, tangential_eq9_history::Eq9History,
        traits::LawOf,
    };
    type Eq89 = LawOf<Hertz, Eq8Damping, Eq9History, false>;

    fn params() -> PairParams {
        PairParams {
            inv_4rstar: 1.0 / 0.005,
            kn: 6.41e4,
            cn: 23.01 * (8.18e-5f64).sqrt(),
            kt: 2.0 / 7.0 * 6.41e4,
            ct: 11.505 * (8.18e-5f64).sqrt(),
            mu: 0.5,
            fn_min: f64::NEG_INFINITY,
            roll: Default::default(),
        }
    }

    #[test]
    fn static_normal_force_is_eq8_elastic_part() {
        let p = params();
        let delta = 1e-5;
        let mut h = DVec3::ZERO;
        let r = DVec3::new(0.005 - delta, 0.0, 0.0);
        let o = pair_force::<Eq89>(
            &p,
            r,
            r.x,
            delta,
            DVec3::ZERO,
            DVec3::ZERO,
            DVec3::ZERO,
            &mut h,
            &mut DVec3::new(0.0, 0.0, 0.0),
            1e-5,
        );
        let expect = 6.41e4 * (delta / 0.005f64).sqrt() * delta;
        assert!((o.f.x - expect).abs() < 1e-15 * expect.max(1.0));
        assert_eq!(o.f.y, 0.0);
        assert_eq!(h, DVec3::ZERO);
    }

    #[test]
    fn sliding_force_is_capped_at_mu_fn_and_history_consistent() {
        let p = params();
        let delta = 1e-5;
        let mut h = DVec3::new(0.0, 1e-3, 0.0); // a large stored displacement
        let r = DVec3::new(0.005 - delta, 0.0, 0.0);
        let o = pair_force::<Eq89>(
            &p,
            r,
            r.x,
            delta,
            DVec3::ZERO,
            DVec3::ZERO,
            DVec3::ZERO,
            &mut h,
            &mut DVec3::new(0.0, 0.0, 0.0),
            1e-5,
        );
        let ft = (o.f - DVec3::X * o.fn_).length();
        assert!((ft - 0.5 * o.fn_).abs() < 1e-12 * o.fn_);
        // stored history reproduces the capped force with zero slip velocity
        let s = (delta * p.inv_4rstar).sqrt();
        assert!(((h * (p.kt * s)).length() - ft).abs() < 1e-12 * ft);
    }

    #[test]
    fn rotation_into_plane_keeps_length() {
        let n = DVec3::new(1.0, 1.0, 0.0).normalize();
        let xi = DVec3::new(0.3, -0.1, 0.2);
        let r = rotate_into_plane(xi, n);
        assert!(r.dot(n).abs() < 1e-15);
        assert!((r.length() - xi.length()).abs() < 1e-15);
    }
}
