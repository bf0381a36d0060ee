//! Statistics of correlated time series: the steady-state start (MSER truncation), the
//! integrated autocorrelation time and the honest standard error of a time average.
//!
//! - **The average** ([`average`]): for a stationary series x_1..x_N sampled every Δt, the
//!   standard error of the mean is SE = s sqrt(2 τ / N), with s² the sample variance and
//!   τ = 1/2 + Σ_{t≥1} ρ(t) the integrated autocorrelation time in samples (ρ the normalised
//!   autocorrelation function; AR(1) with coefficient r: τ = (1 + r)/(2 (1 − r))). ρ(t) is
//!   computed exactly for all lags by FFT (autocovariance with the 1/N normalisation, which
//!   keeps it positive definite). τ is summed with **Geyer's initial monotone sequence**
//!   (Geyer 1992): the pair sums Γ_k = ρ(2k) + ρ(2k+1) are added while positive, each capped
//!   by the one before; τ = Σ Γ_k − 1/2. It needs no tuning constant and keeps a weak slow
//!   component that Sokal's automatic window (smallest M with M ≥ c τ(M), c = 5; [`sokal_tau`])
//!   cuts off: on a series with 9 % of its variance in a component of τ = 200 samples, Sokal
//!   stops at M ≈ 16 and finds τ ≈ 3 instead of 19.5 (test `sokal_misses_a_slow_component`).
//! - **Cross-check** (Flyvbjerg & Petersen 1989): the block-averaging SE with 32 blocks gives
//!   τ_block = N SE_b² / (2 s²). Its own scatter is ±26 % (1/sqrt(2·31) on SE, doubled on τ),
//!   so τ_block > 2 τ (more than 3 of its σ) means the ACF sum missed a slow part: the larger
//!   τ is used and the average is flagged.
//! - **Resolved**: an average over fewer than [`MIN_TAUS`] correlation times (T/τ < 50, with
//!   T = N Δt and τ in seconds) or whose cross-check failed is `resolved: false`: its SE is
//!   itself uncertain by more than ~15 % (Geyer's τ has a relative scatter ≈ sqrt(4 M / N)
//!   over a window of M ≈ 4 τ lags) and slow fluctuations may be missing from it.
//! - **Steady state** (MSER, White 1997): the truncation point d that minimises
//!   Σ_{i>d} (x_i − x̄_d)² / (n − d)² over batch means (batches of n/100 samples), restricted to
//!   d ≤ n/2. A series whose d is n/2 has not reached a steady state within the run.

use serde::{Deserialize, Serialize};

/// Fewest correlation times T/τ in an average that is quoted as resolved.
pub const MIN_TAUS: f64 = 50.0;

/// A time average with its honest standard error and averaging time.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct Average {
    pub mean: f64,
    /// Standard error of the mean, s sqrt(2 τ / N).
    pub se: f64,
    /// Averaging time T = N Δt [s].
    pub avg_s: f64,
    /// Integrated autocorrelation time τ [s] (as used for `se`).
    pub tau_s: f64,
    /// T / τ, the number of correlation times averaged over.
    pub t_over_tau: f64,
    /// The cross-check τ from block averaging with 32 blocks [s] (`None` under 64 samples).
    pub tau_block_s: Option<f64>,
    /// T/τ ≥ 50 and the block cross-check agrees (τ_block ≤ 2 τ).
    pub resolved: bool,
    pub samples: usize,
}

impl Average {
    /// An exact number (no error), e.g. a model constant.
    pub fn exact(v: f64) -> Average {
        Average {
            mean: v,
            resolved: true,
            ..Default::default()
        }
    }
}

/// In-place iterative radix-2 FFT of (re, im) pairs; `inverse` uses e^{+i} (unnormalised).
fn fft(a: &mut [(f64, f64)], inverse: bool) {
    let n = a.len();
    debug_assert!(n.is_power_of_two());
    let mut j = 0usize;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            a.swap(i, j);
        }
    }
    let sign = if inverse { 1.0 } else { -1.0 };
    let mut len = 2;
    while len <= n {
        let ang = sign * 2.0 * std::f64::consts::PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (ur, ui) = a[start + k];
                let (vr, vi) = a[start + k + len / 2];
                let (tr, ti) = (vr * c - vi * s, vr * s + vi * c);
                a[start + k] = (ur + tr, ui + ti);
                a[start + k + len / 2] = (ur - tr, ui - ti);
            }
        }
        len <<= 1;
    }
}

/// The normalised autocorrelation ρ(t), t = 0..N−1, of a series (autocovariance with the
/// 1/N normalisation, by FFT zero-padded to ≥ 2N so that it is not circular). A constant
/// series gives ρ = [1, 0, 0, …].
pub fn autocorrelation(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    if n == 0 {
        return vec![];
    }
    let m = x.iter().sum::<f64>() / n as f64;
    let len = (2 * n).next_power_of_two();
    let mut a: Vec<(f64, f64)> = x.iter().map(|v| (v - m, 0.0)).collect();
    a.resize(len, (0.0, 0.0));
    fft(&mut a, false);
    for v in a.iter_mut() {
        *v = (v.0 * v.0 + v.1 * v.1, 0.0);
    }
    fft(&mut a, true);
    let c0 = a[0].0;
    let mut rho = vec![0.0; n];
    if c0 <= 0.0 {
        rho[0] = 1.0;
        return rho;
    }
    for t in 0..n {
        rho[t] = a[t].0 / c0;
    }
    rho
}

/// Geyer's initial monotone sequence estimate of τ = 1/2 + Σ ρ(t) [samples] and the number of
/// lags it summed.
pub fn geyer_tau(rho: &[f64]) -> (f64, usize) {
    let mut sum = 0.0;
    let mut prev = f64::INFINITY;
    let mut k = 0;
    while 2 * k + 1 < rho.len() {
        let g = (rho[2 * k] + rho[2 * k + 1]).min(prev);
        if g <= 0.0 {
            break;
        }
        sum += g;
        prev = g;
        k += 1;
    }
    (sum - 0.5, 2 * k)
}

/// Sokal's automatic windowing: τ(M) = 1/2 + Σ_{t=1}^{M} ρ(t) at the smallest M ≥ c τ(M)
/// (c = 5), and M. Kept for comparison (see the module doc); [`average`] uses Geyer's.
pub fn sokal_tau(rho: &[f64]) -> (f64, usize) {
    let mut tau = 0.5;
    for (m, r) in rho.iter().enumerate().skip(1) {
        tau += r;
        if m as f64 >= 5.0 * tau {
            return (tau, m);
        }
    }
    (tau, rho.len().saturating_sub(1))
}

/// The time average of a series sampled every `dt` seconds, with its SE, τ and T/τ (see
/// the module doc). `None` under 32 samples (too few to estimate a correlation time).
pub fn average(x: &[f64], dt: f64) -> Option<Average> {
    let n = x.len();
    if n < 32 {
        return None;
    }
    let nf = n as f64;
    let mean = x.iter().sum::<f64>() / nf;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (nf - 1.0);
    // τ ≥ 1/2 (never better than independent samples: an anticorrelated series is quoted
    // with the independent-sample error, a conservative choice)
    let (tau_acf, _) = geyer_tau(&autocorrelation(x));
    let tau_acf = tau_acf.max(0.5);
    let tau_block = (n >= 64 && var > 0.0).then(|| {
        let b = n / 32;
        let means: Vec<f64> = (0..32)
            .map(|k| x[k * b..(k + 1) * b].iter().sum::<f64>() / b as f64)
            .collect();
        let m = means.iter().sum::<f64>() / 32.0;
        let vb = means.iter().map(|v| (v - m).powi(2)).sum::<f64>() / 31.0;
        // SE_b² = vb/32 ; τ_block = N SE_b² / (2 s²)
        nf * (vb / 32.0) / (2.0 * var)
    });
    let agree = tau_block.is_none_or(|tb| tb <= 2.0 * tau_acf);
    let tau = if agree {
        tau_acf
    } else {
        tau_acf.max(tau_block.unwrap_or(0.0))
    };
    let se = if var > 0.0 {
        (var * 2.0 * tau / nf).sqrt()
    } else {
        0.0
    };
    let t_over_tau = nf / tau;
    Some(Average {
        mean,
        se,
        avg_s: nf * dt,
        tau_s: tau * dt,
        t_over_tau,
        tau_block_s: tau_block.map(|t| t * dt),
        resolved: agree && t_over_tau >= MIN_TAUS,
        samples: n,
    })
}

/// The standard error from block averaging: (mean, SE, block size in samples, blocks): the
/// largest SE over block sizes b = 1, 2, 4, … that leave at least 16 blocks. Kept for the
/// speed-vs-error report; the lift uses [`average`].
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

    /// AR(1) of unit variance: x_k = r x_{k−1} + sqrt(1 − r²) e_k, x_0 ~ N(0, 1) (stationary
    /// from the start), from the same LCG Box–Muller normals as [`ar1`].
    fn ar1_eq(n: usize, rho: f64, seed: u64) -> Vec<f64> {
        // ar1 with r = 0 is the plain normal stream e_1, e_2, …
        let e = ar1(n + 1, 0.0, seed);
        let mut x = vec![e[1]; n];
        for k in 1..n {
            x[k] = rho * x[k - 1] + (1.0 - rho * rho).sqrt() * e[k + 1];
        }
        x
    }

    /// Exact variance of the mean of n samples of a unit-variance AR(1):
    /// (1/n) [(1 + r)/(1 − r) − 2 r (1 − r^n) / (n (1 − r)²)].
    fn ar1_var_mean(n: usize, r: f64) -> f64 {
        let nf = n as f64;
        ((1.0 + r) / (1.0 - r) - 2.0 * r * (1.0 - r.powi(n as i32)) / (nf * (1.0 - r).powi(2))) / nf
    }

    #[test]
    fn the_fft_autocorrelation_matches_the_direct_sum() {
        let x = ar1(300, 0.7, 11);
        let rho = autocorrelation(&x);
        let m = x.iter().sum::<f64>() / 300.0;
        let c = |t: usize| {
            (0..300 - t)
                .map(|i| (x[i] - m) * (x[i + t] - m))
                .sum::<f64>()
        };
        for t in [0, 1, 5, 50, 299] {
            assert!((rho[t] - c(t) / c(0)).abs() < 1e-12, "lag {t}");
        }
        let flat = average(&[2.5; 100], 1.0).unwrap();
        assert_eq!((flat.mean, flat.se), (2.5, 0.0));
    }

    #[test]
    fn ar1_tau_and_se_are_found() {
        // r = 0.9: τ = 1.9/0.2 = 9.5 samples. Geyer's window ends where ρ(t) = 0.9^t meets
        // the noise floor 1/sqrt(N) (t ≈ 56), so τ̂ scatters by sqrt(2 (2·56 + 1)/N) ≈ 4 %
        // and the SE by half that: tolerances of 15 % and 8 % are over 3.5 σ.
        let n = 1 << 17;
        let a = average(&ar1_eq(n, 0.9, 7), 0.01).unwrap();
        assert!(
            (a.tau_s / 0.01 / 9.5 - 1.0).abs() < 0.15,
            "tau {}",
            a.tau_s / 0.01
        );
        let exact = ar1_var_mean(n, 0.9).sqrt();
        assert!(
            (a.se / exact - 1.0).abs() < 0.08,
            "SE {} exact {exact}",
            a.se
        );
        assert!((a.avg_s - n as f64 * 0.01).abs() < 1e-9);
        assert!(a.resolved && a.t_over_tau > 10_000.0);
        let tb = a.tau_block_s.unwrap() / 0.01;
        assert!(tb < 2.0 * 9.5 && tb > 0.4 * 9.5, "block cross-check {tb}");
    }

    /// A fast AR(1) (r = 0.5, variance 1, τ = 1.5) plus a weak slow one (r = 0.995,
    /// variance 0.1, τ = 199.5): τ = (1·1.5 + 0.1·199.5)/1.1 = 19.5 samples.
    fn two_component(n: usize, seed: u64) -> Vec<f64> {
        let fast = ar1_eq(n, 0.5, seed);
        let slow = ar1_eq(n, 0.995, seed.wrapping_mul(31).wrapping_add(17));
        fast.iter()
            .zip(&slow)
            .map(|(f, s)| f + 0.1f64.sqrt() * s)
            .collect()
    }

    #[test]
    fn a_slow_component_is_kept() {
        // N = 2^20: Geyer's window reaches ~800 lags, scatter of τ̂ ≈ sqrt(2·1600/N) ≈ 6 %;
        // 20 % is over 3 σ.
        let n = 1 << 20;
        let x = two_component(n, 5);
        let a = average(&x, 1.0).unwrap();
        assert!((a.tau_s / 19.5 - 1.0).abs() < 0.2, "tau {}", a.tau_s);
        assert!(a.resolved);
    }

    #[test]
    fn sokal_misses_a_slow_component() {
        // why the estimator is Geyer's: Sokal's window (c = 5) stops at the fast part
        let x = two_component(1 << 18, 9);
        let (t, m) = sokal_tau(&autocorrelation(&x));
        assert!(t < 8.0 && m < 40, "Sokal tau {t} window {m}");
        let (g, _) = geyer_tau(&autocorrelation(&x));
        assert!(g > 14.0, "Geyer tau {g}");
    }

    #[test]
    fn short_averages_are_flagged() {
        // r = 0.99: τ = 199 samples; 2000 samples are ~10 correlation times (so short a
        // series underestimates τ, by ~40 % at 20 τ: the flag is set on the estimate)
        let a = average(&ar1_eq(2000, 0.99, 3), 1.0).unwrap();
        assert!(
            !a.resolved && a.t_over_tau < MIN_TAUS,
            "T/tau {}",
            a.t_over_tau
        );
        assert!(average(&[1.0; 31], 1.0).is_none());
    }

    /// Coverage: z = (mean − true mean)/SE over many independent series has unit variance.
    /// With K series the sample variance of z scatters by sqrt(2/(K − 1)); the tolerance is
    /// 3.5 of those plus 5 % for the estimator's own scatter (T/τ ≥ 200 here).
    fn z_variance(series: impl Fn(u64) -> Vec<f64>, k: usize) -> f64 {
        let z: Vec<f64> = (0..k as u64)
            .map(|s| {
                let a = average(&series(1000 + s), 1.0).unwrap();
                a.mean / a.se
            })
            .collect();
        let m = z.iter().sum::<f64>() / k as f64;
        z.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (k - 1) as f64
    }

    #[test]
    fn z_scores_have_unit_variance() {
        let k = 400;
        let tol = 3.5 * (2.0 / (k - 1) as f64).sqrt() + 0.05;
        let v = z_variance(|s| ar1_eq(4096, 0.9, s), k);
        assert!(
            (v - 1.0).abs() < tol,
            "AR(1) var(z) = {v} (tolerance {tol})"
        );
        let k = 200;
        let tol = 3.5 * (2.0 / (k - 1) as f64).sqrt() + 0.05;
        let v = z_variance(|s| two_component(1 << 16, s), k);
        assert!(
            (v - 1.0).abs() < tol,
            "two-component var(z) = {v} (tolerance {tol})"
        );
    }

    /// An intruder lattice: N series that share a common slow part (the flow's fluctuations
    /// seen by every intruder), x_k = c s + sqrt(1 − c²) e_k with s, e_k independent
    /// unit-variance AR(1). The case's SE is that of the per-sample mean over the intruders,
    /// whose variance c² + (1 − c²)/N is what the z-scores must see: their variance is 1 (same
    /// tolerance as above). Treating the intruders as independent (SE of one over sqrt(N))
    /// would give var(z) = (c² + (1 − c²)/N) N = 2.5 here, which the test also shows.
    #[test]
    fn the_lattice_mean_carries_the_intruders_correlation() {
        let (n_int, c2, k, len) = (4usize, 0.5f64, 300usize, 4096usize);
        let (a, b) = (c2.sqrt(), (1.0 - c2).sqrt());
        let (mut z, mut z_naive) = (vec![], vec![]);
        for r in 0..k as u64 {
            let s = ar1_eq(len, 0.9, 50_000 + r);
            let each: Vec<Vec<f64>> = (0..n_int as u64)
                .map(|j| {
                    let e = ar1_eq(len, 0.9, 90_000 + 16 * r + j);
                    s.iter().zip(&e).map(|(s, e)| a * s + b * e).collect()
                })
                .collect();
            let mean: Vec<f64> = (0..len)
                .map(|t| each.iter().map(|x| x[t]).sum::<f64>() / n_int as f64)
                .collect();
            let m = average(&mean, 1.0).unwrap();
            z.push(m.mean / m.se);
            let se1 = average(&each[0], 1.0).unwrap().se;
            z_naive.push(m.mean / (se1 / (n_int as f64).sqrt()));
        }
        let var = |v: &[f64]| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64
        };
        let tol = 3.5 * (2.0 / (k - 1) as f64).sqrt() + 0.05;
        let v = var(&z);
        assert!(
            (v - 1.0).abs() < tol,
            "lattice mean var(z) = {v} (tolerance {tol})"
        );
        let naive = var(&z_naive);
        let expected = (c2 + (1.0 - c2) / n_int as f64) * n_int as f64;
        assert!(
            (naive - expected).abs() < 0.2 * expected,
            "independent-intruder SE: var(z) = {naive}, expected {expected}"
        );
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
