//! Combining independent measurements of one quantity (seeds of a case): the inverse-variance
//! weighted mean with its SE, and the check that their scatter agrees with their quoted SEs.
//!
//! x̄ = Σ w_i x_i / Σ w_i, w_i = 1/σ_i², SE(x̄) = 1/sqrt(Σ w_i);
//! χ² = Σ (x_i − x̄)²/σ_i² with n − 1 degrees of freedom; the p-value P(χ²_{n−1} ≥ χ²) =
//! Q((n − 1)/2, χ²/2), the regularised upper incomplete gamma function. A small p (< 0.01)
//! says the quoted SEs understate the seeds' scatter (slow fluctuations missed, or seeds not
//! independent); the averaged SE is then not to be trusted.

use serde::{Deserialize, Serialize};

/// The combination of a set of measurements.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct Combined {
    pub mean: f64,
    pub se: f64,
    pub n: usize,
    pub chi2: f64,
    pub dof: usize,
    /// P(χ²_dof ≥ chi2); 1 with a single measurement.
    pub p_value: f64,
}

/// Weighted mean of (value, SE) pairs; `None` when empty or an SE is not positive and
/// finite or a value is not finite.
pub fn combine(xs: &[(f64, f64)]) -> Option<Combined> {
    if xs.is_empty()
        || xs
            .iter()
            .any(|&(x, s)| !x.is_finite() || !s.is_finite() || s <= 0.0)
    {
        return None;
    }
    let sw: f64 = xs.iter().map(|&(_, s)| 1.0 / (s * s)).sum();
    let mean = xs.iter().map(|&(x, s)| x / (s * s)).sum::<f64>() / sw;
    let chi2: f64 = xs.iter().map(|&(x, s)| ((x - mean) / s).powi(2)).sum();
    let dof = xs.len() - 1;
    Some(Combined {
        mean,
        se: 1.0 / sw.sqrt(),
        n: xs.len(),
        chi2,
        dof,
        p_value: if dof == 0 {
            1.0
        } else {
            gamma_q(dof as f64 / 2.0, chi2 / 2.0)
        },
    })
}

/// ln Γ(a), a > 0 (Lanczos, g = 7, 9 terms; relative error < 1e-14).
fn ln_gamma(a: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if a < 0.5 {
        // reflection
        let pi = std::f64::consts::PI;
        return (pi / (pi * a).sin()).ln() - ln_gamma(1.0 - a);
    }
    let a = a - 1.0;
    let mut s = C[0];
    for (k, c) in C.iter().enumerate().skip(1) {
        s += c / (a + k as f64);
    }
    let t = a + 7.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (a + 0.5) * t.ln() - t + s.ln()
}

/// The regularised upper incomplete gamma Q(a, x) = Γ(a, x)/Γ(a): the series of P for
/// x < a + 1, the Lentz continued fraction of Q beyond (Numerical Recipes §6.2).
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let lead = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        let (mut ap, mut sum, mut del) = (a, 1.0 / a, 1.0 / a);
        for _ in 0..10_000 {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        (1.0 - sum * lead.exp()).max(0.0)
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        lead.exp() * h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi_square_p_values_are_exact() {
        // dof 2: Q(1, x/2) = e^{−x/2}; dof 10 at 18.307 is the tabulated 5 % point, dof 4 at
        // 13.277 the 1 % point (tables print 3 digits after the point: ±2e-4 in p)
        for x in [0.1, 1.0, 5.0, 30.0] {
            assert!((gamma_q(1.0, x / 2.0) - (-x / 2.0f64).exp()).abs() < 1e-13);
        }
        assert!((gamma_q(5.0, 18.307 / 2.0) - 0.05).abs() < 2e-4);
        assert!((gamma_q(2.0, 13.277 / 2.0) - 0.01).abs() < 2e-4);
        // dof 1: Q(1/2, x/2) = erfc(sqrt(x/2)); at x = 3.841459 it is 0.05 (1.96²)
        assert!((gamma_q(0.5, 3.841_459 / 2.0) - 0.05).abs() < 1e-6);
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
    }

    #[test]
    fn weighted_mean_and_its_error() {
        let c = combine(&[(1.0, 0.1), (2.0, 0.2)]).unwrap();
        // w = 100, 25: mean = (100 + 50)/125 = 1.2, SE = 1/sqrt(125)
        assert!((c.mean - 1.2).abs() < 1e-12 && (c.se - 125f64.powf(-0.5)).abs() < 1e-12);
        // χ² = (0.2/0.1)² + (0.8/0.2)² = 4 + 16 = 20, dof 1
        assert!((c.chi2 - 20.0).abs() < 1e-9 && c.dof == 1);
        assert!(combine(&[(1.0, 0.0)]).is_none() && combine(&[]).is_none());
        assert_eq!(combine(&[(3.0, 0.5)]).unwrap().p_value, 1.0);
    }

    /// Synthetic seeds: with honest SEs the p-values are uniform (5 % fall below 0.05, within
    /// the binomial scatter sqrt(0.05·0.95/K) = 0.005 at K = 2000: tolerance 4 of those);
    /// with SEs understated four-fold P(χ²_4 > 9.49/16) = 0.96 of the sets fail.
    #[test]
    fn the_scatter_check_catches_understated_errors() {
        let mut s = 2026u64;
        let mut g = move || {
            let mut u = || {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
            };
            let (u1, u2) = (u(), u());
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        };
        let k = 2000;
        let (mut honest, mut under) = (0usize, 0usize);
        for _ in 0..k {
            let sig = [0.05, 0.08, 0.04, 0.06, 0.05];
            let xs: Vec<(f64, f64)> = sig.iter().map(|&se| (0.7 + se * g(), se)).collect();
            if combine(&xs).unwrap().p_value < 0.05 {
                honest += 1;
            }
            let xs: Vec<(f64, f64)> = xs
                .iter()
                .map(|&(x, se)| (0.7 + 4.0 * (x - 0.7), se))
                .collect();
            if combine(&xs).unwrap().p_value < 0.05 {
                under += 1;
            }
        }
        let f = honest as f64 / k as f64;
        assert!((f - 0.05).abs() < 4.0 * 0.005, "honest fraction {f}");
        assert!(
            under as f64 / k as f64 > 0.9,
            "understated caught {under}/{k}"
        );
    }
}
