//! The seeds of a case as one point of a figure: a sweep with several packing seeds per case
//! draws, for each (θ, y0, ρ_I/ρ_p, d_I/d_p, lattice size, lane spring), the inverse-variance
//! weighted mean over its seeds with SE 1/sqrt(Σ 1/SE_i²) ([`super::seeds::combine`], the
//! numbers of `sweep_seeds.csv`), instead of one overlapping point per seed.
//!
//! Merged: the lift (and F_s/(m_I g_y) = lift − 1, the same weights), ΔP/P0, ΔT/T0, Eq. (32/33)
//! and F_bn, each only where every seed has it with an SE (else `None`: a mean without an
//! honest SE is not drawn); the models without an SE (Jing, van der Vaart, Archimedes, φ) as
//! the plain mean of the seeds; the averaging times added. Everything else is the first
//! seed's. A group of one seed is returned unchanged, and so are the seeds of a group in which
//! one lacks a positive, finite lift SE (no honest weighted mean exists).

use super::experiment::LiftResult;
use super::seeds::combine;
use crate::stats::Average;

/// A derived number of a result and its time average.
type Derived = (Option<f64>, Option<Average>);

/// The key that puts the seeds of one case together (as `sweep_seeds.csv` groups them).
fn key(r: &LiftResult) -> (u64, u64, u64, u64, u32, u64) {
    (
        r.theta_deg.to_bits(),
        r.y0_m.to_bits(),
        r.rho_i_over_rho_p.to_bits(),
        r.d_over_dp.to_bits(),
        r.lattice.map_or(1, |[nx, nz]| nx * nz),
        r.lane_k_z.unwrap_or(0.0).to_bits(),
    )
}

/// One point per case; returns the points (in the order each case first appears) and the
/// largest number of seeds merged into one.
pub fn merge_seeds(rs: &[LiftResult]) -> (Vec<LiftResult>, usize) {
    let mut groups: Vec<Vec<&LiftResult>> = vec![];
    for r in rs {
        match groups.iter_mut().find(|g| key(g[0]) == key(r)) {
            Some(g) => g.push(r),
            None => groups.push(vec![r]),
        }
    }
    let most = groups.iter().map(Vec::len).max().unwrap_or(0);
    let mut out = vec![];
    for g in &groups {
        match merge(g) {
            Some(m) => out.push(m),
            // a seed without a usable lift SE: the seeds stay separate points
            None => out.extend(g.iter().map(|r| (*r).clone())),
        }
    }
    (out, most)
}

/// The merged point; `None` when a seed's lift has no positive, finite SE.
fn merge(g: &[&LiftResult]) -> Option<LiftResult> {
    let mut m = g[0].clone();
    if g.len() == 1 {
        return Some(m);
    }
    let n = g.len() as f64;
    let c = combine(&g.iter().map(|r| (r.lift, r.lift_se)).collect::<Vec<_>>())?;
    m.lift = c.mean;
    m.lift_se = c.se;
    m.spring_over_weight = c.mean - 1.0;
    m.lift_avg_s = g.iter().map(|r| r.lift_avg_s).sum();
    m.lift_resolved = g.iter().all(|r| r.lift_resolved);
    m.seed = 0;
    m.run = format!("{} seeds", g.len());
    // a derived number with its Average: weighted where every seed has an SE
    let both = |f: &dyn Fn(&LiftResult) -> Derived| {
        let xs: Option<Vec<(f64, f64, f64)>> = g
            .iter()
            .map(|r| match f(r) {
                (Some(v), Some(a)) => Some((v, a.se, a.avg_s)),
                _ => None,
            })
            .collect();
        let xs = xs?;
        let c = combine(&xs.iter().map(|&(v, s, _)| (v, s)).collect::<Vec<_>>())?;
        Some((
            c.mean,
            Average {
                mean: c.mean,
                se: c.se,
                avg_s: xs.iter().map(|x| x.2).sum(),
                ..Default::default()
            },
        ))
    };
    let split = |x: Option<(f64, Average)>| (x.map(|p| p.0), x.map(|p| p.1));
    (m.dp_over_p0, m.dp_over_p0_avg) = split(both(&|r| (r.dp_over_p0, r.dp_over_p0_avg)));
    (m.dt_over_t0, m.dt_over_t0_avg) = split(both(&|r| (r.dt_over_t0, r.dt_over_t0_avg)));
    (m.eq33, m.eq33_avg) = split(both(&|r| (r.eq33, r.eq33_avg)));
    (m.f_bn_over_weight, m.f_bn_avg) = split(both(&|r| (r.f_bn_over_weight, r.f_bn_avg)));
    let mean = |f: &dyn Fn(&LiftResult) -> Option<f64>| {
        let xs: Option<Vec<f64>> = g.iter().map(|r| f(r)).collect();
        xs.map(|x| x.iter().sum::<f64>() / n)
    };
    m.jing = mean(&|r| r.jing);
    m.vdv_b130 = mean(&|r| r.vdv_b130);
    m.vdv_b93 = mean(&|r| r.vdv_b93);
    m.archimedes = mean(&|r| r.archimedes);
    m.phi = mean(&|r| r.phi);
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seed(d: f64, seed: u64, lift: f64, se: f64, dp: f64) -> LiftResult {
        let avg = |mean: f64, se: f64| Average {
            mean,
            se,
            avg_s: 10.0,
            ..Default::default()
        };
        LiftResult {
            d_over_dp: d,
            rho_i_over_rho_p: 1.0,
            theta_deg: 25.0,
            y0_m: 0.04,
            seed,
            lift,
            lift_se: se,
            lift_avg_s: 10.0,
            lift_resolved: true,
            spring_over_weight: lift - 1.0,
            dp_over_p0: Some(dp),
            dp_over_p0_avg: Some(avg(dp, 0.01)),
            jing: Some(1.2 + seed as f64 * 0.01),
            ..Default::default()
        }
    }

    /// Two seeds at d = 2 (1.0 ± 0.1 and 1.4 ± 0.1: mean 1.2 ± 0.1/√2) become one point with
    /// the numbers of `sweep_seeds.csv`; the single seed at d = 4 stays as it is; a number
    /// one seed lacks is not drawn.
    #[test]
    fn the_seeds_of_a_case_become_one_weighted_point() {
        let mut b = seed(2.0, 2, 1.4, 0.1, -0.04);
        b.eq33 = Some(1.0);
        let rs = vec![
            seed(2.0, 1, 1.0, 0.1, -0.02),
            seed(4.0, 1, 0.9, 0.05, 0.1),
            b,
        ];
        let (pts, most) = merge_seeds(&rs);
        assert_eq!((pts.len(), most), (2, 2));
        let p = &pts[0];
        assert!((p.lift - 1.2).abs() < 1e-12 && (p.lift_se - 0.1 / 2f64.sqrt()).abs() < 1e-12);
        assert!((p.spring_over_weight - 0.2).abs() < 1e-12);
        assert!((p.dp_over_p0.unwrap() + 0.03).abs() < 1e-12);
        let a = p.dp_over_p0_avg.unwrap();
        assert!((a.se - 0.01 / 2f64.sqrt()).abs() < 1e-12 && a.avg_s == 20.0);
        assert!((p.jing.unwrap() - 1.215).abs() < 1e-12);
        assert_eq!(
            (p.eq33, p.lift_avg_s, p.run.as_str()),
            (None, 20.0, "2 seeds")
        );
        assert_eq!(pts[1], rs[1]);
        // a seed without an SE: no mean, both seeds drawn as they are
        let mut c = seed(2.0, 2, 1.4, 0.0, -0.04);
        c.lift_se = f64::NAN;
        let (pts, _) = merge_seeds(&[seed(2.0, 1, 1.0, 0.1, -0.02), c]);
        assert_eq!(pts.len(), 2);
        assert_eq!((pts[0].lift, pts[1].seed), (1.0, 2));
    }
}
