//! Fig. 12 and Fig. 13 from the DEM alone: for one intruder size, the lift L = F_lift/(m_I g_y)
//! against ρ_p/ρ_I. If the lift force F_lift does not depend on the intruder's density (the
//! premise of Eq. 33, L = (2 − e^x) ρ_p/ρ_I), L is a straight line through the origin,
//! L = s ρ_p/ρ_I, and the intruder is neutrally buoyant (L = 1) at ρ_I/ρ_p = s.
//!
//! The fit is the weighted least-squares line through the origin (York's fit with exact x,
//! [`super::york::fit_through_origin`]): s = Σ w x L / Σ w x², w = 1/SE(L)², with
//! SE(s) = (Σ w x²)^(−1/2) from the quoted SEs alone. Its χ² = Σ w (L − s x)² on n − 1
//! degrees of freedom tests the linearity (Eq. 33's claim): a small p-value means the points
//! do not lie on one line through the origin within their SEs.

use super::experiment::LiftResult;
use super::york::{Point, fit_through_origin};

/// The fit of one intruder size (and height, angle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DensityFit {
    pub d_over_dp: f64,
    pub theta_deg: f64,
    pub y0_m: f64,
    /// The number of density ratios.
    pub n: usize,
    /// s = dL/d(ρ_p/ρ_I), the neutral-buoyancy ratio ρ_I/ρ_p, and its SE.
    pub slope: f64,
    pub slope_se: f64,
    pub chi2: f64,
    pub dof: usize,
    /// P(χ²_dof ≥ chi2).
    pub p_value: f64,
}

/// One fit per (d_I/d_p, θ, y0) with at least two distinct density ratios, in that order,
/// over the cases of the paper's set-up (intruders free in z: cases with a lane spring are
/// left out).
pub fn density_fits(rs: &[&LiftResult]) -> Vec<DensityFit> {
    let rs: Vec<&LiftResult> = rs
        .iter()
        .copied()
        .filter(|r| r.lane_k_z.is_none())
        .collect();
    let mut keys: Vec<(f64, f64, f64)> = rs
        .iter()
        .map(|r| (r.d_over_dp, r.theta_deg, r.y0_m))
        .collect();
    keys.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    keys.dedup();
    let mut out = Vec::new();
    for (d, th, y0) in keys {
        let pts: Vec<Point> = rs
            .iter()
            .filter(|r| r.d_over_dp == d && r.theta_deg == th && r.y0_m == y0)
            .filter(|r| r.lift_se > 0.0 && r.rho_i_over_rho_p > 0.0)
            .map(|r| {
                let x = 1.0 / r.rho_i_over_rho_p;
                // x is exact: an SE far below any lift SE makes York's fit the weighted
                // least-squares line in y alone
                Point {
                    x,
                    y: r.lift,
                    sx: 1e-9 * x,
                    sy: r.lift_se,
                    r: 0.0,
                }
            })
            .collect();
        let mut xs: Vec<f64> = pts.iter().map(|p| p.x).collect();
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        if xs.len() < 2 {
            continue;
        }
        if let Some(f) = fit_through_origin(&pts) {
            let dof = pts.len() - 1;
            out.push(DensityFit {
                d_over_dp: d,
                theta_deg: th,
                y0_m: y0,
                n: pts.len(),
                slope: f.b,
                slope_se: f.se_b,
                chi2: f.chi2,
                dof,
                p_value: super::seeds::gamma_q(dof as f64 / 2.0, f.chi2 / 2.0),
            });
        }
    }
    out
}

/// The fits as a CSV with a header that names the columns.
pub fn density_fits_csv(fits: &[DensityFit]) -> String {
    let mut s = String::from(
        "# lift L = F_lift/(m_I g_y) against rho_p/rho_I per intruder size, weighted least-squares line through the origin L = s rho_p/rho_I (Eq. 33's form; src/lift/density_fit.rs)\n\
         # slope = s = the neutral-buoyancy ratio rho_I/rho_p (L = 1), slope_se from the quoted lift SEs; chi2 on dof = n - 1 tests the linearity, p_value = P(chi2_dof >= chi2)\n\
         d_over_dp,theta_deg,y0_m,n,slope,slope_se,chi2,dof,p_value\n",
    );
    for f in fits {
        s += &format!(
            "{},{},{},{},{:.6e},{:.6e},{:.4},{},{:.4}\n",
            f.d_over_dp, f.theta_deg, f.y0_m, f.n, f.slope, f.slope_se, f.chi2, f.dof, f.p_value
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(d: f64, rho: f64, lift: f64, se: f64) -> LiftResult {
        LiftResult {
            d_over_dp: d,
            rho_i_over_rho_p: rho,
            theta_deg: 25.0,
            y0_m: 0.1,
            lift,
            lift_se: se,
            ..LiftResult::default()
        }
    }

    /// The slope is the closed-form weighted least-squares slope through the origin,
    /// s = Σ w x L / Σ w x², SE (Σ w x²)^(−1/2), and χ² = Σ w (L − s x)².
    #[test]
    fn the_fit_is_weighted_least_squares_through_the_origin() {
        let pts = [(0.5, 1.9, 0.05), (1.0, 0.97, 0.04), (2.0, 0.52, 0.03)];
        let rs: Vec<LiftResult> = pts
            .iter()
            .map(|&(rho, l, se)| case(4.0, rho, l, se))
            .collect();
        let refs: Vec<&LiftResult> = rs.iter().collect();
        let f = density_fits(&refs);
        assert_eq!(f.len(), 1);
        let f = f[0];
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for &(rho, l, se) in &pts {
            let (x, w) = (1.0 / rho, 1.0 / (se * se));
            sxy += w * x * l;
            sxx += w * x * x;
        }
        let s = sxy / sxx;
        let chi2: f64 = pts
            .iter()
            .map(|&(rho, l, se)| ((l - s / rho) / se).powi(2))
            .sum();
        assert!((f.slope - s).abs() < 1e-9 * s, "{} vs {s}", f.slope);
        assert!((f.slope_se - sxx.powf(-0.5)).abs() < 1e-6 * f.slope_se);
        assert!(
            (f.chi2 - chi2).abs() < 1e-6 * chi2.max(1e-12),
            "{} vs {chi2}",
            f.chi2
        );
        assert_eq!((f.n, f.dof), (3, 2));
        // P(χ²_2 ≥ c) = e^(−c/2)
        assert!((f.p_value - (-chi2 / 2.0).exp()).abs() < 1e-9);
    }

    /// Points exactly on a line through the origin: that slope, χ² = 0, p = 1; one density
    /// ratio gives no fit, and sizes are fitted apart.
    #[test]
    fn exact_lines_and_what_is_not_fitted() {
        let mut rs = vec![
            case(4.0, 0.5, 1.8, 0.05),
            case(4.0, 2.0, 0.45, 0.05),
            case(2.0, 1.0, 1.1, 0.05),
        ];
        rs.push(case(8.0, 1.0, 0.7, 0.01));
        rs.push(case(8.0, 1.0, 0.72, 0.01));
        let refs: Vec<&LiftResult> = rs.iter().collect();
        let f = density_fits(&refs);
        assert_eq!(f.len(), 1, "{f:?}");
        assert!((f[0].slope - 0.9).abs() < 1e-9);
        assert!(f[0].chi2 < 1e-12 && (f[0].p_value - 1.0).abs() < 1e-9);
        assert!(
            density_fits_csv(&f)
                .lines()
                .nth(3)
                .unwrap()
                .starts_with("4,25,0.1,2,")
        );
    }
}
