//! Error propagation by the delta method: the SE of f(x̄_1, …, x̄_k), a smooth function of
//! averages, from the SEs of its arguments.
//!
//! f(x̄) ≈ f(μ) + Σ g_i (x̄_i − μ_i), g_i = ∂f/∂x_i at x̄ (central differences,
//! h_i = 1e-6 max(|x̄_i|, 1e-12), second-order accurate: relative error ~1e-10).
//! - Independent arguments (measured in different runs): SE(f)² = Σ (g_i SE_i)².
//! - Arguments averaged from the same samples (P1 and T1 of one probe, seen at the same
//!   times): their errors are correlated. Then f's fluctuation is the linear series
//!   z_k = Σ g_i x_{i,k}, whose mean has the SE of [`crate::stats::average`] with its
//!   own correlation time: this carries the cross-correlation exactly to first order.
//!   [`through_series`] does that and adds the independent arguments in quadrature.
//! - Arguments from the same run whose joint series is not kept (φ, h_c, I_θ and μ of the
//!   reference run come from different accumulators, blocked at different times): their
//!   covariances are unknown, so [`same_run_bound`] adds their terms linearly,
//!   |Σ g_i δ_i| ≤ Σ |g_i| SE_i (Cauchy–Schwarz: the largest SE any correlation allows), and
//!   independent arguments (another run's) in quadrature with that sum.

use crate::stats::{Average, average};

/// ∂f/∂x_i at x by central differences.
pub fn gradient(f: &dyn Fn(&[f64]) -> f64, x: &[f64]) -> Vec<f64> {
    (0..x.len())
        .map(|i| {
            let h = 1e-6 * x[i].abs().max(1e-12);
            let mut a = x.to_vec();
            let mut b = x.to_vec();
            a[i] += h;
            b[i] -= h;
            (f(&a) - f(&b)) / (2.0 * h)
        })
        .collect()
}

/// f at the means of independent averages, with the propagated SE; the averaging time and
/// T/τ are the shortest of the arguments' (the least resolved input), `resolved` only if
/// every argument is.
pub fn independent(f: &dyn Fn(&[f64]) -> f64, args: &[Average]) -> Average {
    let x: Vec<f64> = args.iter().map(|a| a.mean).collect();
    let g = gradient(f, &x);
    let var: f64 = g.iter().zip(args).map(|(g, a)| (g * a.se).powi(2)).sum();
    combine_meta(f(&x), var.sqrt(), args)
}

/// f(x_1..x_k, y_1..y_m) where the x are averages of one run with unknown covariances and
/// the y independent of them: SE² = (Σ_i |g_i| SE(x_i))² + Σ_j (g_j SE(y_j))².
pub fn same_run_bound(f: &dyn Fn(&[f64]) -> f64, same: &[Average], others: &[Average]) -> Average {
    let mut all = same.to_vec();
    all.extend_from_slice(others);
    let x: Vec<f64> = all.iter().map(|a| a.mean).collect();
    let g = gradient(f, &x);
    let lin: f64 = same.iter().zip(&g).map(|(a, g)| (g * a.se).abs()).sum();
    let quad: f64 = others
        .iter()
        .zip(&g[same.len()..])
        .map(|(a, g)| (g * a.se).powi(2))
        .sum();
    combine_meta(f(&x), (lin * lin + quad).sqrt(), &all)
}

/// The meta-data of a derived number: the least resolved argument's averaging time, τ and
/// T/τ (an exact argument, `samples == 0`, does not count).
fn combine_meta(mean: f64, se: f64, args: &[Average]) -> Average {
    let measured: Vec<&Average> = args.iter().filter(|a| a.samples > 0).collect();
    let worst = measured
        .iter()
        .min_by(|a, b| a.t_over_tau.total_cmp(&b.t_over_tau));
    Average {
        mean,
        se,
        avg_s: worst.map_or(0.0, |a| a.avg_s),
        tau_s: worst.map_or(0.0, |a| a.tau_s),
        t_over_tau: worst.map_or(f64::INFINITY, |a| a.t_over_tau),
        tau_block_s: worst.and_then(|a| a.tau_block_s),
        resolved: args.iter().all(|a| a.resolved),
        samples: worst.map_or(0, |a| a.samples),
    }
}

/// f(x̄_1..x̄_k, y_1..y_m) where the x are means of the sample series `series` (same
/// length, same times, sampled every `dt` s) and the y independent averages `others`
/// (another run's): the SE of the x part from the linear series Σ g_i x_{i,k} (their
/// correlation included), the y part in quadrature. `None` if the series are too short.
pub fn through_series(
    f: &dyn Fn(&[f64]) -> f64,
    series: &[&[f64]],
    dt: f64,
    others: &[Average],
) -> Option<Average> {
    let n = series.first()?.len();
    if series.iter().any(|s| s.len() != n) {
        return None;
    }
    let means: Vec<f64> = series
        .iter()
        .map(|s| s.iter().sum::<f64>() / n as f64)
        .collect();
    let mut x = means.clone();
    x.extend(others.iter().map(|a| a.mean));
    let g = gradient(f, &x);
    let z: Vec<f64> = (0..n)
        .map(|k| (0..series.len()).map(|i| g[i] * series[i][k]).sum())
        .collect();
    let zs = average(&z, dt)?;
    let var_y: f64 = others
        .iter()
        .enumerate()
        .map(|(j, a)| (g[series.len() + j] * a.se).powi(2))
        .sum();
    let mut all = vec![zs];
    all.extend_from_slice(others);
    Some(combine_meta(f(&x), (zs.se.powi(2) + var_y).sqrt(), &all))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn avg(mean: f64, se: f64) -> Average {
        Average {
            mean,
            se,
            avg_s: 10.0,
            tau_s: 0.1,
            t_over_tau: 100.0,
            tau_block_s: None,
            resolved: true,
            samples: 1000,
        }
    }

    #[test]
    fn the_ratio_of_independent_averages() {
        // ΔT/T0 = (T1 − T0)/T0: SE² = (SE1/T0)² + (T1 SE0/T0²)²
        let (t1, t0) = (avg(1.2, 0.03), avg(1.0, 0.02));
        let r = independent(&|x: &[f64]| (x[0] - x[1]) / x[1], &[t1, t0]);
        let exact = ((0.03f64 / 1.0).powi(2) + (1.2f64 * 0.02 / 1.0).powi(2)).sqrt();
        assert!((r.mean - 0.2).abs() < 1e-12);
        assert!((r.se - exact).abs() < 1e-9 * exact, "{} {exact}", r.se);
        let e = independent(
            &|x: &[f64]| x[0].exp(),
            &[avg(0.5, 0.01), Average::exact(2.0)],
        );
        assert!((e.se - 0.5f64.exp() * 0.01).abs() < 1e-10);
    }

    #[test]
    fn the_same_run_bound_is_the_worst_correlation() {
        // f = x − y with x, y of one run, SEs 0.03 and 0.04: the bound 0.07 is the SE at
        // correlation −1 (the largest); with an independent z (SE 0.02) added, sqrt(0.07² + 0.02²)
        let (x, y, z) = (avg(2.0, 0.03), avg(1.0, 0.04), avg(5.0, 0.02));
        let b = same_run_bound(&|v: &[f64]| v[0] - v[1], &[x, y], &[]);
        assert!((b.mean - 1.0).abs() < 1e-12 && (b.se - 0.07).abs() < 1e-9);
        let c = same_run_bound(&|v: &[f64]| v[0] - v[1] + v[2], &[x, y], &[z]);
        assert!((c.se - (0.07f64.powi(2) + 0.02f64.powi(2)).sqrt()).abs() < 1e-9);
        // the bound is reached: at correlation −1, δx = 0.03 e, δy = −0.04 e for one unit e
        let worst = ((0.03f64 * 1.0) - (-0.04 * 1.0)).abs();
        assert!((b.se - worst).abs() < 1e-9);
    }

    #[test]
    fn correlated_arguments_through_their_series() {
        // x_k = a_k + b_k, y_k = a_k − b_k with independent unit normals a, b of variances
        // 4 and 1: f = x̄ + ȳ = 2 ā has SE 2·2/sqrt(N); f = x̄ − ȳ = 2 b̄ has SE 2/sqrt(N).
        // Treated as independent both would get sqrt(5 + 5)/sqrt(N). The series' own SE
        // estimate scatters by ~1/sqrt(2 N/(2τ)) < 2 % at N = 20000: tolerance 8 %.
        let n = 20_000;
        let mut s = 99u64;
        let mut u = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let mut g = move || {
            let (u1, u2) = (u(), u());
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        };
        let (a, b): (Vec<f64>, Vec<f64>) = (0..n).map(|_| (2.0 * g(), g())).unzip();
        let x: Vec<f64> = a.iter().zip(&b).map(|(a, b)| a + b).collect();
        let y: Vec<f64> = a.iter().zip(&b).map(|(a, b)| a - b).collect();
        let sum = through_series(&|v: &[f64]| v[0] + v[1], &[&x, &y], 1.0, &[]).unwrap();
        let diff = through_series(&|v: &[f64]| v[0] - v[1], &[&x, &y], 1.0, &[]).unwrap();
        let sn = (n as f64).sqrt();
        assert!(
            (sum.se * sn / 4.0 - 1.0).abs() < 0.08,
            "sum SE {}",
            sum.se * sn
        );
        assert!(
            (diff.se * sn / 2.0 - 1.0).abs() < 0.08,
            "diff SE {}",
            diff.se * sn
        );
        // an independent argument adds in quadrature: f = x̄ · c, c = 3 ± 0.1
        let p = through_series(&|v: &[f64]| v[0] * v[1], &[&x], 1.0, &[avg(3.0, 0.1)]).unwrap();
        let xm = x.iter().sum::<f64>() / n as f64;
        let sx = through_series(&|v: &[f64]| v[0], &[&x], 1.0, &[])
            .unwrap()
            .se;
        let want = ((3.0 * sx).powi(2) + (xm * 0.1).powi(2)).sqrt();
        assert!((p.se - want).abs() < 1e-6 * want);
    }
}
