//! Weighted straight-line fits with errors in both coordinates (York et al. 2004, "Unified
//! equations for the slope, intercept, and standard errors of the best straight line",
//! Am. J. Phys. 72, 367), for Eq. (29)'s a.
//!
//! Each point (X_i, Y_i) has standard errors σx_i, σy_i and error correlation r_i; weights
//! ω(X_i) = 1/σx_i², ω(Y_i) = 1/σy_i², α_i = sqrt(ω(X_i) ω(Y_i)). For a trial slope b,
//! W_i = ω(X_i) ω(Y_i) / (ω(X_i) + b² ω(Y_i) − 2 b r_i α_i),
//! U_i = X_i − X̄, V_i = Y_i − Ȳ (X̄ = Σ W X / Σ W),
//! β_i = W_i [U_i/ω(Y_i) + b V_i/ω(X_i) − (b U_i + V_i) r_i/α_i],
//! b ← Σ W_i β_i V_i / Σ W_i β_i U_i, iterated to convergence; a = Ȳ − b X̄.
//! Standard errors from the adjusted points x_i = X̄ + β_i (x̄ = Σ W x / Σ W, u_i = x_i − x̄):
//! σ_b² = 1/Σ W_i u_i², σ_a² = 1/Σ W_i + x̄² σ_b². Through the origin (a fixed at 0) the
//! same equations hold with X̄ = Ȳ = x̄ = 0. These σ are from the quoted point errors alone
//! (not rescaled by the goodness of fit); the fit's χ² = Σ W_i (Y_i − b X_i − a)² is returned
//! so that a caller can check the scatter against them (χ²/(n − 2) ≈ 1).

/// One point with its standard errors and their correlation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub sx: f64,
    pub sy: f64,
    pub r: f64,
}

/// A York fit y = a + b x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    pub a: f64,
    pub b: f64,
    pub se_a: f64,
    pub se_b: f64,
    /// Σ W_i (Y_i − a − b X_i)² and its degrees of freedom.
    pub chi2: f64,
    pub dof: usize,
}

fn solve(p: &[Point], through_origin: bool) -> Option<Fit> {
    let need = if through_origin { 1 } else { 2 };
    if p.len() < need + 1
        || p.iter().any(|q| {
            let ok = [q.x, q.y, q.sx, q.sy].iter().all(|v| v.is_finite())
                && q.sx > 0.0
                && q.sy > 0.0
                && q.r.abs() < 1.0;
            !ok
        })
    {
        return None;
    }
    let wx: Vec<f64> = p.iter().map(|q| 1.0 / (q.sx * q.sx)).collect();
    let wy: Vec<f64> = p.iter().map(|q| 1.0 / (q.sy * q.sy)).collect();
    let al: Vec<f64> = wx.iter().zip(&wy).map(|(a, b)| (a * b).sqrt()).collect();
    // start from the ordinary least-squares slope
    let n = p.len() as f64;
    let (mx, my) = if through_origin {
        (0.0, 0.0)
    } else {
        (
            p.iter().map(|q| q.x).sum::<f64>() / n,
            p.iter().map(|q| q.y).sum::<f64>() / n,
        )
    };
    let sxx: f64 = p.iter().map(|q| (q.x - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let mut b = p.iter().map(|q| (q.x - mx) * (q.y - my)).sum::<f64>() / sxx;
    let mut state = None;
    for _ in 0..1000 {
        let w: Vec<f64> = (0..p.len())
            .map(|i| wx[i] * wy[i] / (wx[i] + b * b * wy[i] - 2.0 * b * p[i].r * al[i]))
            .collect();
        let sw: f64 = w.iter().sum();
        let (xb, yb) = if through_origin {
            (0.0, 0.0)
        } else {
            (
                (0..p.len()).map(|i| w[i] * p[i].x).sum::<f64>() / sw,
                (0..p.len()).map(|i| w[i] * p[i].y).sum::<f64>() / sw,
            )
        };
        let beta: Vec<f64> = (0..p.len())
            .map(|i| {
                let (u, v) = (p[i].x - xb, p[i].y - yb);
                w[i] * (u / wy[i] + b * v / wx[i] - (b * u + v) * p[i].r / al[i])
            })
            .collect();
        let num: f64 = (0..p.len()).map(|i| w[i] * beta[i] * (p[i].y - yb)).sum();
        let den: f64 = (0..p.len()).map(|i| w[i] * beta[i] * (p[i].x - xb)).sum();
        if den == 0.0 {
            return None;
        }
        let nb = num / den;
        let done = (nb - b).abs() <= 1e-15 * nb.abs().max(1e-300);
        b = nb;
        state = Some((w, sw, xb, yb, beta));
        if done {
            break;
        }
    }
    let (w, sw, xb, yb, beta) = state?;
    let a = yb - b * xb;
    let xs: Vec<f64> = beta.iter().map(|be| xb + be).collect();
    let xbar = if through_origin {
        0.0
    } else {
        (0..p.len()).map(|i| w[i] * xs[i]).sum::<f64>() / sw
    };
    let suu: f64 = (0..p.len()).map(|i| w[i] * (xs[i] - xbar).powi(2)).sum();
    if suu <= 0.0 || !b.is_finite() {
        return None;
    }
    let se_b = (1.0 / suu).sqrt();
    let se_a = if through_origin {
        0.0
    } else {
        (1.0 / sw + xbar * xbar / suu).sqrt()
    };
    let chi2 = (0..p.len())
        .map(|i| w[i] * (p[i].y - a - b * p[i].x).powi(2))
        .sum();
    Some(Fit {
        a,
        b,
        se_a,
        se_b,
        chi2,
        dof: p.len() - need,
    })
}

/// The York fit y = a + b x; `None` with fewer than 3 points, a non-positive or non-finite
/// error, |r| ≥ 1, or all X equal.
pub fn fit(points: &[Point]) -> Option<Fit> {
    solve(points, false)
}

/// The York fit through the origin, y = b x (a = 0, `se_a` = 0); `None` with fewer than 2
/// points or bad errors.
pub fn fit_through_origin(points: &[Point]) -> Option<Fit> {
    solve(points, true)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pearson's data with York's weights (York 1966; York et al. 2004, Table I).
    fn pearson_york() -> Vec<Point> {
        let x = [0.0, 0.9, 1.8, 2.6, 3.3, 4.4, 5.2, 6.1, 6.5, 7.4];
        let wx = [
            1000.0, 1000.0, 500.0, 800.0, 200.0, 80.0, 60.0, 20.0, 1.8, 1.0,
        ];
        let y = [5.9, 5.4, 4.4, 4.6, 3.5, 3.7, 2.8, 2.8, 2.4, 1.5];
        let wy = [1.0, 1.8, 4.0, 8.0, 20.0, 20.0, 70.0, 70.0, 100.0, 500.0];
        (0..10)
            .map(|i| Point {
                x: x[i],
                y: y[i],
                sx: 1.0 / f64::sqrt(wx[i]),
                sy: 1.0 / f64::sqrt(wy[i]),
                r: 0.0,
            })
            .collect()
    }

    #[test]
    fn pearson_york_benchmark() {
        // York et al. 2004 and Cantrell 2008 (Table 1, York's equations): b = −0.4805334,
        // a = 5.4799102 (printed to 7 digits: ±1e-6), σ_a = 0.2950, σ_b = 0.0580 (printed to
        // 4 digits: ±5e-5)
        let f = fit(&pearson_york()).unwrap();
        assert!((f.b + 0.480_533_4).abs() < 1e-6, "b {}", f.b);
        assert!((f.a - 5.479_910_2).abs() < 1e-6, "a {}", f.a);
        assert!((f.se_b - 0.0580).abs() < 5e-5, "se_b {}", f.se_b);
        assert!((f.se_a - 0.2950).abs() < 5e-5, "se_a {}", f.se_a);
        assert_eq!(f.dof, 8);
    }

    /// A normal stream from an LCG (Box–Muller), deterministic.
    fn normals(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            let mut u = || {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
            };
            let (u1, u2) = (u(), u());
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        }
    }

    #[test]
    fn through_the_origin_recovers_a_known_slope_with_honest_errors() {
        // y = b x with b = 1/0.55 (Eq. 29's a = 0.55), errors in both coordinates of
        // different sizes per point; over K data sets the z-scores (b̂ − b)/σ_b have unit
        // variance: sample-variance scatter sqrt(2/(K − 1)) = 0.063 at K = 500, tolerance
        // 4 of those plus 5 % for the nonlinearity of the fit at these errors.
        let b_true = 1.0 / 0.55;
        let mut g = normals(42);
        let k = 500;
        let z: Vec<f64> = (0..k)
            .map(|_| {
                let pts: Vec<Point> = (0..7)
                    .map(|i| {
                        let x = 0.1 + 0.1 * i as f64;
                        let (sx, sy) = (0.01 + 0.005 * i as f64, 0.03 + 0.01 * (i % 3) as f64);
                        Point {
                            x: x + sx * g(),
                            y: b_true * x + sy * g(),
                            sx,
                            sy,
                            r: 0.0,
                        }
                    })
                    .collect();
                let f = fit_through_origin(&pts).unwrap();
                (f.b - b_true) / f.se_b
            })
            .collect();
        let m = z.iter().sum::<f64>() / k as f64;
        let v = z.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (k - 1) as f64;
        assert!(m.abs() < 4.0 / (k as f64).sqrt(), "bias {m}");
        assert!((v - 1.0).abs() < 4.0 * 0.063 + 0.05, "var(z) {v}");
    }

    #[test]
    fn bad_points_are_refused() {
        let mut p = pearson_york();
        assert!(fit(&p[..2]).is_none());
        p[3].sx = 0.0;
        assert!(fit(&p).is_none());
        p[3].sx = f64::NAN;
        assert!(fit_through_origin(&p).is_none());
    }
}
