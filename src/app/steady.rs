//! `granlift steady RUN`: is a run's flow steady? The thermo series (kinetic energy and mean
//! u_x of the mobile particles) cut into consecutive windows of W seconds; in each window the
//! mean with its standard error from the integrated autocorrelation time (estimated once
//! over all windows, [`windows`]); the drift b (per second, relative to the mean) from a
//! least-squares line through the window means, over every tail of windows.
//!
//! The line through the K window means (equal weights, the windows being of equal length):
//! b = Σ (t − t̄)(m − m̄) / S_tt, S_tt = Σ (t − t̄)². Its SE is the larger of the one from the
//! scatter about the line, sqrt(Σ r² / (ν S_tt)) (ν = K − 2; this also covers window SEs
//! that are too small, e.g. from a τ estimated on a short window, and a curved approach), and
//! the one propagated from the window SEs, sqrt(Σ (t − t̄)² SE_k²) / S_tt. The window means
//! are treated as independent, which holds when W is many correlation times (each window's
//! T/τ is reported). With few windows b/SE is t-distributed with ν degrees of freedom.
//!
//! "Steady from t_s": the earliest window start from which the trend over the remaining
//! windows (at least [`MIN_TAIL`]) is within 2 SE of zero for both series (later starts are
//! not required to be flat too: with many correlated tests at 2 SE a flat series would fail
//! one too often). On a flat series (AR(1) noise, 12 windows of 9–17 τ; `tests/steady.rs`)
//! that is the first window in 88 % of 300 replicas, as two tests at 2 SE should give. A flow
//! that drifts slower than its SE can resolve looks steady: the SE of the drift is printed
//! with it.
//!
//! Writes `RUN/steady.csv` atomically (its header names the columns) and prints a table.

use crate::output::atomic::write_atomic;
use crate::output::provenance::Provenance;
use crate::output::reader::Table;
use crate::stats::{autocorrelation, geyer_tau};
use std::path::Path;

/// The fewest windows a trend is fitted to (ν = 3 degrees of freedom: fewer make b/SE so
/// heavy-tailed that "within 2 SE" means little).
pub const MIN_TAIL: usize = 5;

/// The series `steady` reads from `thermo.csv`.
pub const SERIES: [&str; 2] = ["mean_ux_m_s", "kinetic_energy_j"];

/// One window of one series.
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    pub t0: f64,
    pub t1: f64,
    pub mean: f64,
    /// Standard error of `mean`, from the pooled correlation time.
    pub se: f64,
    /// The pooled correlation time τ [s].
    pub tau_s: f64,
    /// The window's length over τ.
    pub t_over_tau: f64,
}

/// A line through window means: slope [unit/s] and its SE, χ²/ν of the window means about
/// it (their scatter in units of their SEs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trend {
    pub slope: f64,
    pub se: f64,
    pub chi2_per_dof: f64,
    /// The mean of the window means (to express the slope relative to it).
    pub mean: f64,
}

/// The analysis of one series.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesReport {
    pub name: String,
    pub windows: Vec<Window>,
    /// The trend over windows k.. for every k with at least [`MIN_TAIL`] windows left, by k
    /// (`None` where a window SE is zero or not finite).
    pub tails: Vec<Option<Trend>>,
}

/// The whole analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Steady {
    pub window_s: f64,
    pub series: Vec<SeriesReport>,
    /// The start of the first window from which every series is flat (see the module doc).
    pub steady_from: Option<f64>,
}

/// The least-squares line through the window means (t_k, m_k ± se_k), equal weights (the
/// windows are of equal length); `None` under 3 points or with a zero SE.
pub fn trend(t: &[f64], m: &[f64], se: &[f64]) -> Option<Trend> {
    let k = t.len();
    if k < 3 || se.iter().any(|s| !(*s > 0.0) || !s.is_finite()) {
        return None;
    }
    let kf = k as f64;
    let tb = t.iter().sum::<f64>() / kf;
    let mb = m.iter().sum::<f64>() / kf;
    let stt: f64 = t.iter().map(|t| (t - tb).powi(2)).sum();
    let stm: f64 = (0..k).map(|i| (t[i] - tb) * (m[i] - mb)).sum();
    let slope = stm / stt;
    let r: Vec<f64> = (0..k).map(|i| m[i] - mb - slope * (t[i] - tb)).collect();
    let nu = (k - 2) as f64;
    let chi2_per_dof = (0..k).map(|i| (r[i] / se[i]).powi(2)).sum::<f64>() / nu;
    // from the scatter about the line, and propagated from the windows' own SEs
    let se_scatter = (r.iter().map(|r| r * r).sum::<f64>() / nu / stt).sqrt();
    let se_windows = (0..k)
        .map(|i| ((t[i] - tb) * se[i]).powi(2))
        .sum::<f64>()
        .sqrt()
        / stt;
    Some(Trend {
        slope,
        se: se_scatter.max(se_windows),
        chi2_per_dof,
        mean: mb,
    })
}

/// Cut `(t, x)` (sampled every `dt` s) into windows of `window_s` from `from` on; the last,
/// partial window is dropped. Errors when a window holds under 32 samples.
///
/// The correlation time τ is estimated once, from the whole series less a least-squares
/// quadratic in time (Geyer's initial monotone sequence, [`crate::stats::geyer_tau`]).
/// A window of ten τ gives a τ biased low, and so do residuals about each window's own mean
/// (they integrate to zero over a window); a smooth trend over the whole span removes the
/// approach to steady state without that bias. Each window's SE is s_k sqrt(2 τ / N_k).
pub fn windows(
    t: &[f64],
    x: &[f64],
    dt: f64,
    from: f64,
    window_s: f64,
) -> Result<Vec<Window>, String> {
    let t_end = t.last().copied().unwrap_or(from);
    let mut spans = vec![];
    // window k is [from + k W, from + (k + 1) W) (no accumulated rounding); it is complete
    // when its last sample, t1 − dt, exists
    for k in 0.. {
        let (t0, t1) = (from + k as f64 * window_s, from + (k + 1) as f64 * window_s);
        if t1 > t_end + 1.5 * dt {
            break;
        }
        let sel: Vec<f64> = (0..t.len())
            .filter(|&i| t[i] > t0 - 0.5 * dt && t[i] <= t1 - 0.5 * dt)
            .map(|i| x[i])
            .collect();
        if sel.len() < 32 {
            return Err(format!(
                "a window of {window_s} s holds {} thermo samples, fewer than the 32 a standard error needs; give a longer --window",
                sel.len()
            ));
        }
        spans.push((t0, t1, sel));
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let pooled: Vec<f64> = spans
        .iter()
        .flat_map(|(_, _, v)| v.iter().copied())
        .collect();
    let resid = detrend_quadratic(&pooled);
    let tau = geyer_tau(&autocorrelation(&resid)).0.max(0.5);
    Ok(spans
        .into_iter()
        .map(|(t0, t1, v)| {
            let n = v.len() as f64;
            let m = mean(&v);
            let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
            Window {
                t0,
                t1,
                mean: m,
                se: (var * 2.0 * tau / n).sqrt(),
                tau_s: tau * dt,
                t_over_tau: n / tau,
            }
        })
        .collect())
}

/// The residuals of `x` (equally spaced) about its least-squares quadratic in the sample
/// index.
fn detrend_quadratic(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let c = 0.5 * (n as f64 - 1.0);
    // orthogonal polynomials on the centred index: 1, u, u² − ⟨u²⟩
    let u: Vec<f64> = (0..n).map(|k| k as f64 - c).collect();
    let u2m = u.iter().map(|u| u * u).sum::<f64>() / n as f64;
    let p2: Vec<f64> = u.iter().map(|u| u * u - u2m).collect();
    let proj = |p: &[f64], r: &[f64]| {
        let pp: f64 = p.iter().map(|v| v * v).sum();
        if pp > 0.0 {
            p.iter().zip(r).map(|(p, r)| p * r).sum::<f64>() / pp
        } else {
            0.0
        }
    };
    let m = x.iter().sum::<f64>() / n.max(1) as f64;
    let (b, q) = (proj(&u, x), proj(&p2, x));
    (0..n).map(|k| x[k] - m - b * u[k] - q * p2[k]).collect()
}

/// Analyse the thermo series `(t, columns)` sampled every `dt` s.
pub fn analyse(
    t: &[f64],
    columns: &[(String, Vec<f64>)],
    dt: f64,
    from: f64,
    window_s: f64,
) -> Result<Steady, String> {
    let mut series = vec![];
    for (name, x) in columns {
        let w = windows(t, x, dt, from, window_s)?;
        let tails = (0..(w.len() + 1).saturating_sub(MIN_TAIL))
            .map(|k| {
                let s = &w[k..];
                let tm: Vec<f64> = s.iter().map(|w| 0.5 * (w.t0 + w.t1)).collect();
                let m: Vec<f64> = s.iter().map(|w| w.mean).collect();
                let se: Vec<f64> = s.iter().map(|w| w.se).collect();
                trend(&tm, &m, &se)
            })
            .collect();
        series.push(SeriesReport {
            name: name.clone(),
            windows: w,
            tails,
        });
    }
    let n_tails = series.iter().map(|s| s.tails.len()).min().unwrap_or(0);
    let flat = |k: usize| {
        series
            .iter()
            .all(|s| s.tails[k].is_some_and(|t| t.slope.abs() <= 2.0 * t.se))
    };
    // the earliest start whose tail is flat
    let steady_from = (0..n_tails)
        .find(|&k| flat(k))
        .map(|k| series[0].windows[k].t0);
    Ok(Steady {
        window_s,
        series,
        steady_from,
    })
}

/// `granlift steady RUN`: read `RUN/thermo.csv`, write `RUN/steady.csv`, return the table
/// to print.
pub fn report(run: &Path, from: Option<f64>, window_s: f64) -> Result<String, String> {
    if !(window_s.is_finite() && window_s > 0.0) {
        return Err(format!(
            "--window must be a positive number of seconds, got {window_s}"
        ));
    }
    let path = run.join("thermo.csv");
    let tab = Table::read(&path)?;
    let t = tab.column("t_s")?;
    if t.len() < 2 {
        return Err(format!("{}: fewer than two rows", path.display()));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let from = from.unwrap_or(t[0]);
    if !from.is_finite() || from < t[0] - 0.5 * dt || from >= t[t.len() - 1] {
        return Err(format!(
            "--from {from} s is outside the thermo series (t = {} .. {} s)",
            t[0],
            t[t.len() - 1]
        ));
    }
    let cols: Vec<(String, Vec<f64>)> = SERIES
        .iter()
        .map(|c| tab.column(c).map(|v| (c.to_string(), v)))
        .collect::<Result<_, _>>()?;
    // granlift writes NaN for an undefined figure; a series with one has no trend
    for (name, v) in std::iter::once(("t_s".to_string(), t.clone())).chain(cols.iter().cloned()) {
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "{}:{}: {name} is {} (not a finite number); steady needs finite values",
                path.display(),
                tab.lines[k],
                v[k]
            ));
        }
    }
    let st = analyse(&t, &cols, dt, from, window_s)?;
    if st.series[0].windows.len() < MIN_TAIL {
        return Err(format!(
            "{}: {:.3} s of thermo from t = {from} s make {} windows of {window_s} s; a trend needs {MIN_TAIL}",
            path.display(),
            t[t.len() - 1] - from,
            st.series[0].windows.len()
        ));
    }
    write_atomic(&run.join("steady.csv"), csv(&st, run).as_bytes())
        .map_err(|e| format!("writing {}: {e}", run.join("steady.csv").display()))?;
    Ok(table(&st))
}

/// The column prefix of a series in `steady.csv`.
pub fn prefix(series: &str) -> &'static str {
    match series {
        "mean_ux_m_s" => "ux",
        "kinetic_energy_j" => "ke",
        _ => "x",
    }
}

fn csv(st: &Steady, run: &Path) -> String {
    let mut s = format!(
        "# granlift {} steady: windows of thermo.csv\n",
        env!("CARGO_PKG_VERSION")
    );
    s += &format!("# {}\n", Provenance::current().header_line());
    s += &format!(
        "# run {} window {} s; steady from {}\n",
        run.display(),
        st.window_s,
        st.steady_from
            .map_or("never (not steady)".to_string(), |t| format!(
                "t = {} s",
                ns(t)
            ))
    );
    s +=
        "# t0_s, t1_s: the window; per series (ux: mean_ux_m_s [m/s], ke: kinetic_energy_j [J]):\n";
    s += "# <p>_mean, <p>_se: the window mean and its standard error (pooled correlation time); <p>_tau_s: that time; <p>_t_over_tau: window over it;\n";
    s += "# <p>_tail_slope_per_s, <p>_tail_slope_se_per_s: the line through this and every later window mean, over their mean (relative drift per second; NaN under 5 windows);\n";
    s += "# <p>_tail_chi2_per_dof: the scatter of those window means about the line in units of their SEs\n";
    let mut head = vec!["t0_s".to_string(), "t1_s".to_string()];
    for r in &st.series {
        let p = prefix(&r.name);
        for c in [
            "mean",
            "se",
            "tau_s",
            "t_over_tau",
            "tail_slope_per_s",
            "tail_slope_se_per_s",
            "tail_chi2_per_dof",
        ] {
            head.push(format!("{p}_{c}"));
        }
    }
    s += &head.join(",");
    s += "\n";
    for k in 0..st.series[0].windows.len() {
        let w0 = &st.series[0].windows[k];
        let mut row = vec![ns(w0.t0).to_string(), ns(w0.t1).to_string()];
        for r in &st.series {
            let w = &r.windows[k];
            let (b, e, c) = r
                .tails
                .get(k)
                .copied()
                .flatten()
                .map_or((f64::NAN, f64::NAN, f64::NAN), |t| {
                    (t.slope / t.mean, t.se / t.mean.abs(), t.chi2_per_dof)
                });
            for v in [w.mean, w.se, w.tau_s, w.t_over_tau, b, e, c] {
                row.push(format!("{v:e}"));
            }
        }
        s += &row.join(",");
        s += "\n";
    }
    s
}

fn table(st: &Steady) -> String {
    let mut s = String::new();
    for r in &st.series {
        s += &format!(
            "{}\n  window            mean ± SE              T/τ   drift from here [%/s]\n",
            r.name
        );
        for (k, w) in r.windows.iter().enumerate() {
            let drift = r
                .tails
                .get(k)
                .copied()
                .flatten()
                .map_or(String::new(), |t| {
                    format!(
                        "{:+.3} ± {:.3}",
                        100.0 * t.slope / t.mean,
                        100.0 * t.se / t.mean.abs()
                    )
                });
            s += &format!(
                "  {:7.2}–{:7.2} s  {:.5e} ± {:.1e}  {:6.0}   {drift}\n",
                w.t0, w.t1, w.mean, w.se, w.t_over_tau
            );
        }
    }
    s += &match st.steady_from {
        Some(t) => format!(
            "steady from t = {} s: from there to the end the drift of every series is within 2 SE of zero\n",
            ns(t)
        ),
        None => format!(
            "not steady: from every window start with {MIN_TAIL} windows left, a series drifts by more than 2 SE\n"
        ),
    };
    s
}

/// A window time rounded to the nanosecond, so that `from + k W` prints as the time it
/// names (33.71005, not 33.710049999999995).
fn ns(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_through_exact_points_has_their_slope() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let m = [1.0, 1.5, 2.0, 2.5];
        let r = trend(&t, &m, &[0.1; 4]).unwrap();
        assert!((r.slope - 0.5).abs() < 1e-12);
        assert!(r.chi2_per_dof < 1e-20);
        // no scatter: the SE propagated from the windows, sqrt(Σ (t − t̄)² 0.01) / S_tt
        assert!((r.se - (0.01f64 / 5.0).sqrt()).abs() < 1e-12);
        assert!(trend(&t[..2], &m[..2], &[0.1; 2]).is_none());
        assert!(trend(&t, &m, &[0.1, 0.0, 0.1, 0.1]).is_none());
    }

    #[test]
    fn scatter_beyond_the_errors_sets_the_slope_error() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let m = [0.0, 1.0, 0.0, 1.0, 0.0];
        let r = trend(&t, &m, &[0.01; 5]).unwrap();
        assert!(r.slope.abs() < 1e-12);
        assert!(r.chi2_per_dof > 100.0);
        // residuals 0.4, −0.6, 0.4, −0.6, 0.4 (mean 0.4): Σ r² = 1.2, ν = 3, S_tt = 10
        assert!((r.se - (1.2f64 / 3.0 / 10.0).sqrt()).abs() < 1e-12);
    }
}
