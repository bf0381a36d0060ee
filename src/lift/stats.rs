//! Statistics of correlated time series: the steady-state start (MSER truncation) and the
//! standard error of the mean from block averaging.
//!
//! - **Block averaging** (Flyvbjerg & Petersen 1989): the series is cut into blocks of
//!   b = 1, 2, 4, … samples; SE(b) = sd(block means)/sqrt(n_b − 1). For b well beyond the
//!   correlation time SE(b) reaches a plateau, the true standard error. We report the
//!   largest SE(b) over block sizes that still leave at least 16 blocks (a conservative
//!   plateau estimate) and that block size.
//! - **Steady state** (MSER, White 1997): the truncation point d that minimises
//!   Σ_{i>d} (x_i − x̄_d)² / (n − d)² over batch means (batches of n/100 samples), restricted to
//!   d ≤ n/2. A series whose d is n/2 has not reached a steady state within the run.

/// The standard error from block averaging: (mean, SE, block size in samples, blocks).
pub fn block_average(x: &[f64]) -> Option<(f64, f64, usize, usize)> {
    let n = x.len();
    if n < 32 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut best = (0.0, 1usize, n);
    let mut b = 1usize;
    while n / b >= 16 {
        let nb = n / b;
        let means: Vec<f64> = (0..nb)
            .map(|k| x[k * b..(k + 1) * b].iter().sum::<f64>() / b as f64)
            .collect();
        let m = means.iter().sum::<f64>() / nb as f64;
        let var = means.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (nb - 1) as f64;
        let se = (var / nb as f64).sqrt();
        if se >= best.0 {
            best = (se, b, nb);
        }
        b *= 2;
    }
    Some((mean, best.0, best.1, best.2))
}

/// MSER truncation: index of the first steady sample, and whether it was found in the first
/// half (`true`) or the series never settled (`false`, index n/2).
pub fn mser(x: &[f64]) -> (usize, bool) {
    let n = x.len();
    if n < 20 {
        return (0, true);
    }
    let batch = (n / 100).max(1);
    let nb = n / batch;
    let means: Vec<f64> = (0..nb)
        .map(|k| x[k * batch..(k + 1) * batch].iter().sum::<f64>() / batch as f64)
        .collect();
    let mut best = (f64::INFINITY, 0usize);
    for d in 0..=nb / 2 {
        let tail = &means[d..];
        let m = tail.iter().sum::<f64>() / tail.len() as f64;
        let ss = tail.iter().map(|v| (v - m).powi(2)).sum::<f64>();
        let score = ss / (tail.len() * tail.len()) as f64;
        if score < best.0 {
            best = (score, d);
        }
    }
    let settled = best.1 < nb / 2;
    (best.1 * batch, settled)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ar1(n: usize, rho: f64, seed: u64) -> Vec<f64> {
        let mut s = seed;
        let mut g = || {
            // Box–Muller from a 64-bit LCG
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u1 = ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u2 = ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        };
        let mut x = vec![0.0; n];
        for k in 1..n {
            x[k] = rho * x[k - 1] + (1.0 - rho * rho).sqrt() * g();
        }
        x
    }

    #[test]
    fn block_average_finds_the_correlated_error() {
        // AR(1) with ρ = 0.9: SE = sqrt((1 + ρ)/(1 − ρ) / n) = sqrt(19/n)
        let n = 1 << 16;
        let x = ar1(n, 0.9, 7);
        let (_, se, b, _) = block_average(&x).unwrap();
        let exact = (19.0 / n as f64).sqrt();
        assert!(b > 1, "a block size beyond the correlation time");
        // the plateau estimate of one series is itself uncertain by ~1/sqrt(2·16): ±25 %
        assert!((se / exact - 1.0).abs() < 0.35, "SE {se}, exact {exact}");
        // the naive estimate is ~4.4 times too small
        let naive = (1.0 / n as f64).sqrt();
        assert!(se > 3.0 * naive);
    }

    #[test]
    fn mser_cuts_the_transient() {
        let mut x = ar1(10_000, 0.5, 3);
        for (k, v) in x.iter_mut().enumerate().take(3000) {
            *v += 5.0 * (1.0 - k as f64 / 3000.0);
        }
        let (d, settled) = mser(&x);
        assert!(settled && (2000..4500).contains(&d), "truncation at {d}");
        let never: Vec<f64> = (0..1000).map(|k| k as f64).collect();
        assert!(!mser(&never).1, "a ramp never settles");
    }
}
