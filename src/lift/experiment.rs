//! Evaluating an intruder run (`granlift lift RUNDIR [--reference REFDIR]`): the measured lift
//! with its error bar, the like-for-like ΔP/P0 and ΔT/T0, and every model's prediction.
//!
//! Protocol:
//! 1. The averaging window starts at the latest of: the scene's averaging start
//!    (`output.profiles.start`, after the insertion transient), the MSER steady-state point of
//!    the flow's kinetic energy and mean u_x (thermo.csv), and the MSER point of the spring
//!    force (tether.csv). It ends with the run.
//! 2. F_lift = −(F_s + F_g): L = F_lift/(ρ_I V_I g_y) = 1 − ⟨F_s,y⟩/(m_I g_y), with the
//!    standard error of ⟨F_s,y⟩ from its integrated autocorrelation time
//!    ([`crate::stats::average`]), which is reported with T/τ and `lift_resolved`.
//! 3. P1, T1: the intruder run's point probe over the window; P0, T0: the reference run's
//!    probe channel of the same d_I (same CG radii, same height); P0 also hydrostatic,
//!    ρ_p φ |g_y| (h_c − y0).
//! 4. φ, h_c, I_θ and μ at y0 come from the reference run's profiles; φ_I from the radical
//!    Voronoi cell of the intruder in the final state.

use super::models::*;
use super::propagate::{same_run_bound, through_series};
pub use super::window::{AveragingWindow, averaging_window};
use crate::output::reader::{Table, f64_field, read_json};
use crate::stats::{Average, average};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Everything measured and predicted for one intruder run. Forces normalised by m_I g_y.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
#[serde(default)]
pub struct LiftResult {
    pub run: String,
    pub d_over_dp: f64,
    pub rho_i_over_rho_p: f64,
    pub theta_deg: f64,
    pub y0_m: f64,
    pub seed: u64,
    /// Bed diameter d_p [m].
    pub d_p_m: f64,
    /// Averaging window [s] and how it was chosen.
    pub window_s: [f64; 2],
    pub window_reason: String,
    pub flow_steady: bool,
    /// F_lift/(m_I g_y) and its standard error.
    pub lift: f64,
    pub lift_se: f64,
    /// The spring force's averaging time T [s], integrated autocorrelation time τ [s], T/τ,
    /// and whether the average is resolved (T/τ ≥ 50, block cross-check agrees).
    pub lift_avg_s: f64,
    pub lift_tau_s: f64,
    pub lift_t_over_tau: f64,
    pub lift_resolved: bool,
    /// −⟨F_s,y⟩/(m_I g_y): the paper's F_s of Fig. 6 (upward net force held by the spring).
    pub spring_over_weight: f64,
    pub p1_pa: f64,
    pub t1_j: f64,
    /// The intruder run's probe averages with their SE, T, τ and flags.
    pub p1: Option<Average>,
    pub t1: Option<Average>,
    pub p0_pa: Option<f64>,
    pub t0_j: Option<f64>,
    /// The reference run's probe averages.
    pub p0: Option<Average>,
    pub t0: Option<Average>,
    pub p0_hydrostatic_pa: Option<f64>,
    /// The P0 and T0 that `dp_over_p0`, `dt_over_t0` and the models divide by: "centred on
    /// bed particles" (the chosen reading, docs/delta-p.md) or "fixed point y0" (a reference
    /// run without centred parts); `p0_pa`/`t0_j` are the fixed point's either way.
    #[serde(default)]
    pub p0_basis: String,
    pub dp_over_p0: Option<f64>,
    pub dt_over_t0: Option<f64>,
    pub phi: Option<f64>,
    pub phi_i: Option<f64>,
    pub i_theta: Option<f64>,
    pub mu_bulk: Option<f64>,
    /// Eq. (28) F_bn/(m_I g_y), Eq. (32)/(33), Jing, van der Vaart (b0 = 130, 93), Archimedes.
    pub f_bn_over_weight: Option<f64>,
    pub eq33: Option<f64>,
    pub neutral_rho_i_over_rho_p: Option<f64>,
    pub jing: Option<f64>,
    pub vdv_b130: Option<f64>,
    pub vdv_b93: Option<f64>,
    pub vdv_sigma: f64,
    pub archimedes: Option<f64>,
    /// An intruder lattice's (nx, nz) (`None`: one intruder); the lift, P1 and T1 are then
    /// per-sample means over its intruders.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lattice: Option<[u32; 2]>,
    /// A lattice's smallest surface gap between two intruders over the whole run, over d_p,
    /// and whether it stayed at least 2 (`MIN_GAP_DP`; a case whose gap fell below is invalid).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_gap_over_dp: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap_valid: Option<bool>,
    /// The intruders' lane spring k_z [N/m] (`None`: free in z, the paper's set-up).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lane_k_z: Option<f64>,
    /// What made this evaluation (commit, compiler, threads, CPU).
    #[serde(default)]
    pub provenance: crate::output::provenance::Provenance,
    /// What made the evaluated run (its summary.json's; `None` for a run by a granlift
    /// before provenance, or one without a summary).
    #[serde(default)]
    pub run_provenance: Option<crate::output::provenance::Provenance>,
    /// ΔP/P0 and ΔT/T0 under every reading of Eq. (10), P0 three ways (`delta_p.rs`), or why
    /// they are not available.
    #[serde(default)]
    pub delta_p: Option<super::delta_p::DeltaPReport>,
    #[serde(default)]
    pub delta_p_unavailable: Option<String>,
    /// SEs by propagation (with the averaging time and flags of the least resolved input).
    pub dp_over_p0_avg: Option<Average>,
    pub dt_over_t0_avg: Option<Average>,
    pub eq33_avg: Option<Average>,
    pub f_bn_avg: Option<Average>,
    pub neutral_avg: Option<Average>,
    /// The reference run's bulk figures with their block SEs (its summary.json `bulk_se`,
    /// `app/run/bulk_blocks.rs`; the mean is the whole average's value, as in `phi`, …):
    /// φ, h_c [m], I_θ, μ at y0. `None` for a reference run without block series.
    pub phi_avg: Option<Average>,
    /// φ_I over the averaging window from the run's `phi_i.csv` (then also `phi_i`).
    pub phi_i_avg: Option<Average>,
    pub h_c_avg: Option<Average>,
    pub i_theta_avg: Option<Average>,
    pub mu_avg: Option<Average>,
    /// P0 hydrostatic, ρ_p φ g_y (h_c − y0) [Pa], and the models by propagation: φ, h_c,
    /// I_θ, μ of the reference run with the same-run bound
    /// (`propagate::same_run_bound`), φ_I of the intruder run in quadrature.
    pub p0_hydrostatic_avg: Option<Average>,
    pub jing_avg: Option<Average>,
    pub archimedes_avg: Option<Average>,
    pub vdv_b130_avg: Option<Average>,
    pub vdv_b93_avg: Option<Average>,
}

/// A CSV with `#` comments: the column names and the rows (the strict reader of
/// [`crate::output::reader`]: a malformed or missing value is an error with file, line and
/// column).
pub fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let t = Table::read(path)?;
    Ok((t.columns, t.rows))
}

/// The P and T series of a probe channel over a time window, and their sample interval [s]
/// (`None`: no probe.csv or fewer than two samples of d_I in the window; a malformed
/// probe.csv is an error).
#[allow(clippy::type_complexity)]
fn probe_series(
    dir: &Path,
    d_i: f64,
    t0: f64,
    t1: f64,
) -> Result<Option<(Vec<f64>, Vec<f64>, f64)>, String> {
    let Some(tab) = Table::read_if_present(&dir.join("probe.csv"))? else {
        return Ok(None);
    };
    let (t, d, p, tt) = (
        tab.column("t_s")?,
        tab.column("d_i_m")?,
        tab.column("p_pa")?,
        tab.column("temperature_j")?,
    );
    let sel: Vec<usize> = (0..t.len())
        .filter(|&k| (d[k] - d_i).abs() < 1e-9 && t[k] >= t0 && t[k] <= t1 + 1e-12)
        .collect();
    if sel.len() < 2 {
        return Ok(None);
    }
    let dt = (t[sel[sel.len() - 1]] - t[sel[0]]) / (sel.len() - 1) as f64;
    Ok(Some((
        sel.iter().map(|&k| p[k]).collect(),
        sel.iter().map(|&k| tt[k]).collect(),
        dt,
    )))
}

/// The intruder's radical Voronoi solid fraction φ_I = V_I/Ṽ_I in a run's final state.
pub fn intruder_phi_i(dir: &Path, scene: &crate::scene::Scene) -> Option<f64> {
    let model = crate::scene::resolve(scene);
    let ck = crate::sim::checkpoint::read_for(&dir.join("checkpoint.bin"), scene).ok()?;
    let st = &ck.state;
    let isp = model.intruder_species? as u8;
    let slot = st.species.iter().position(|&s| s == isp)?;
    let (sites, b) = super::intruder_cell::sites(st, &model);
    Some(super::intruder_cell::phi_i(&sites, &b, slot))
}

/// Evaluate an intruder run folder against an optional reference run folder.
pub fn evaluate(dir: &Path, reference: Option<&Path>, sigma: f64) -> Result<LiftResult, String> {
    let scene_text = std::fs::read_to_string(dir.join("scene.ron"))
        .map_err(|e| format!("cannot read {}/scene.ron: {e}", dir.display()))?;
    let scene: crate::scene::Scene = crate::scene::load::ron_options()
        .from_str(&scene_text)
        .map_err(|e| format!("{}/scene.ron: {e}", dir.display()))?;
    let intr = scene
        .intruder
        .clone()
        .ok_or_else(|| format!("{} is not an intruder run", dir.display()))?;
    let model = crate::scene::resolve(&scene);
    let d_p = model.d_ref;
    let rho_p = model.rho_ref;
    let g_y = model.gravity.y.abs();
    let m_i = intr.density * volume(intr.diameter);
    let weight = m_i * g_y;
    let AveragingWindow {
        t0,
        reason,
        flow_steady,
        t: ts,
        spring: fs,
    } = averaging_window(dir, &scene)?;
    let win: Vec<f64> = (0..ts.len())
        .filter(|&i| ts[i] >= t0)
        .map(|i| fs[i])
        .collect();
    let t1 = ts.last().copied().unwrap_or(t0);
    // the tether sample interval: tether_every steps of dt
    let dt_s = scene.time.dt * scene.output.tether_every as f64;
    let fs_avg = average(&win, dt_s)
        .ok_or_else(|| format!("{}: too few tether samples after {t0:.3} s", dir.display()))?;
    let (mean_fs, se_fs) = (fs_avg.mean, fs_avg.se);
    let mut r = LiftResult {
        run: dir.display().to_string(),
        d_over_dp: intr.diameter / d_p,
        rho_i_over_rho_p: intr.density / rho_p,
        theta_deg: scene.gravity.theta_deg,
        y0_m: intr.y0,
        seed: scene.seed,
        d_p_m: d_p,
        window_s: [t0, t1],
        window_reason: reason,
        flow_steady,
        lift: 1.0 - mean_fs / weight,
        lift_se: se_fs / weight,
        lift_avg_s: fs_avg.avg_s,
        lift_tau_s: fs_avg.tau_s,
        lift_t_over_tau: fs_avg.t_over_tau,
        lift_resolved: fs_avg.resolved,
        spring_over_weight: -mean_fs / weight,
        vdv_sigma: sigma,
        provenance: crate::output::provenance::Provenance::current(),
        ..Default::default()
    };
    r.lane_k_z = intr.k_z;
    if let Some(l) = intr.lattice {
        use crate::scene::intruder_lattice::MIN_GAP_DP;
        r.lattice = Some([l.nx, l.nz]);
        // the smallest gap over the whole run, not only the window
        let tether = Table::read(&dir.join("tether.csv"))?;
        if let Ok(g) = tether.column("min_gap_m") {
            let min = g.iter().copied().fold(f64::INFINITY, f64::min);
            if min.is_finite() {
                r.min_gap_over_dp = Some(min / d_p);
                r.gap_valid = Some(min >= MIN_GAP_DP * d_p);
            }
        }
    }
    let probe = probe_series(dir, intr.diameter, t0, t1)?;
    if let Some((ps, tts, dt)) = &probe {
        r.p1 = average(ps, *dt);
        r.t1 = average(tts, *dt);
        r.p1_pa = ps.iter().sum::<f64>() / ps.len() as f64;
        r.t1_j = tts.iter().sum::<f64>() / tts.len() as f64;
    }
    let run_summary: Option<serde_json::Value> =
        crate::output::reader::read_json_if_present(&dir.join("summary.json"))?;
    r.run_provenance = run_summary
        .and_then(|v| v.get("provenance").cloned())
        .map(serde_json::from_value)
        .transpose()
        .map_err(|e| format!("{}/summary.json: provenance: {e}", dir.display()))?;
    // a damaged checkpoint is an error here, not a silently missing φ_I
    crate::sim::checkpoint::read_for(&dir.join("checkpoint.bin"), &scene)
        .map_err(|e| e.to_string())?;
    r.phi_i = intruder_phi_i(dir, &scene);
    // φ_I over the window from the run's series (phi_i.csv), which replaces the final
    // state's single value where the run wrote one
    if let Some(tab) = Table::read_if_present(&dir.join("phi_i.csv"))? {
        let (t, p) = (tab.column("t_s")?, tab.column("phi_i")?);
        let k: Vec<usize> = (0..t.len())
            .filter(|&k| t[k] >= t0 && t[k] <= t1 + 1e-12)
            .collect();
        let x: Vec<f64> = k.iter().map(|&k| p[k]).collect();
        if x.len() >= 2 {
            let dt = (t[k[k.len() - 1]] - t[k[0]]) / (x.len() - 1) as f64;
            r.phi_i_avg = average(&x, dt);
            if let Some(a) = r.phi_i_avg {
                r.phi_i = Some(a.mean);
            }
        }
    }
    let rho_ratio = rho_p / intr.density;
    let d = r.d_over_dp;
    if let Some(refdir) = reference {
        let sp = refdir.join("summary.json");
        let s: serde_json::Value = read_json(&sp)?;
        let phi = f64_field(&s, "phi_bulk", &sp, true)?;
        let h_c = f64_field(&s, "h_c_m", &sp, true)?;
        r.phi = phi;
        // absent when the reference run has no CG profiles
        r.i_theta = f64_field(&s, "I_theta", &sp, false)?;
        if let (Some(phi), Some(h_c)) = (phi, h_c) {
            r.p0_hydrostatic_pa = Some(rho_p * phi * g_y * (h_c - intr.y0));
        }
        // the bulk figures' block SEs; the value quoted is the whole average's
        let bulk = |name: &str, value: Option<f64>| -> Result<Option<Average>, String> {
            let Some(v) = s.get("bulk_se").and_then(|b| b.get(name)) else {
                return Ok(None);
            };
            let a: Average = serde_json::from_value(v.clone())
                .map_err(|e| format!("{}: bulk_se.{name}: {e}", sp.display()))?;
            Ok(value.map(|mean| Average { mean, ..a }))
        };
        r.phi_avg = bulk("phi_bulk", phi)?;
        r.h_c_avg = bulk("h_c_m", h_c)?;
        r.i_theta_avg = bulk("I_theta", r.i_theta)?;
        // μ at y0 from the reference CG profile
        // (no mu_bulk column: the reference run has no CG profiles)
        if let Some(prof) = Table::read_if_present(&refdir.join("profiles.csv"))?
            && prof.has("mu_bulk")
        {
            let (y, mu) = (prof.column("y_m")?, prof.column("mu_bulk")?);
            if let Some(k) = y.iter().position(|&v| v >= intr.y0) {
                r.mu_bulk = Some(mu[k]);
            }
        }
        r.mu_avg = bulk("mu_at_y0", r.mu_bulk)?;
        let y0 = intr.y0;
        r.p0_hydrostatic_avg = match (r.phi_avg, r.h_c_avg) {
            (Some(p), Some(h)) => Some(same_run_bound(
                &|v| rho_p * v[0] * g_y * (v[1] - y0),
                &[p, h],
                &[],
            )),
            _ => None,
        };
        // the reference probe over its whole window
        if let Some((ps, tts, dt)) =
            probe_series(refdir, intr.diameter, f64::NEG_INFINITY, f64::INFINITY)?
        {
            r.p0 = average(&ps, dt);
            r.t0 = average(&tts, dt);
            r.p0_pa = Some(ps.iter().sum::<f64>() / ps.len() as f64);
            r.t0_j = Some(tts.iter().sum::<f64>() / tts.len() as f64);
        }
        let whole = [f64::NEG_INFINITY, f64::INFINITY];
        let hydro = r.p0_hydrostatic_pa;
        match super::delta_p::evaluate(dir, refdir, intr.diameter, [t0, t1], whole, hydro) {
            Ok(d) => r.delta_p = Some(d),
            Err(e) => r.delta_p_unavailable = Some(e),
        }
        // P0 and T0 that ΔP/P0, ΔT/T0 and the models divide by: those of the chosen reading
        // (centred on bed particles, docs/delta-p.md), else the fixed point's
        let centred = r.delta_p.as_ref().and_then(|d| d.chosen_references());
        let (p0_mean, t0_mean) = match centred {
            Some((p, t)) => (Some(p.value), Some(t.value)),
            None => (r.p0_pa, r.t0_j),
        };
        // only where this run has its own probe series (without one there is no P1, T1: a
        // ΔP/P0 of −1 would be silently wrong)
        if let (Some(p0), Some(t0v), true) = (p0_mean, t0_mean, probe.is_some()) {
            r.p0_basis = if centred.is_some() {
                "centred on bed particles"
            } else {
                "fixed point y0"
            }
            .into();
            r.dp_over_p0 = Some((r.p1_pa - p0) / p0);
            r.dt_over_t0 = Some((r.t1_j - t0v) / t0v);
        }
        // the references with their SEs for the propagation (a reference series of 32 samples
        // or more); the centred P0 and T0 carry the averaging time, τ and resolution of the
        // same reference run's fixed-point series, which their SEs were computed beside
        let refs: Option<[Average; 2]> = match (centred, r.p0, r.t0) {
            (Some((p0c, t0c)), Some(p0), Some(t0a)) => Some([
                Average {
                    mean: p0c.value,
                    se: p0c.se,
                    ..p0
                },
                Average {
                    mean: t0c.value,
                    se: t0c.se,
                    ..t0a
                },
            ]),
            (None, Some(p0), Some(t0a)) => Some([p0, t0a]),
            _ => None,
        };
        // propagated SEs: v = [P1, T1 | P0, T0], P1 and T1 through their joint series
        if let (Some((ps, tts, dt)), Some(refs)) = (&probe, refs) {
            let s: [&[f64]; 2] = [ps, tts];
            let x = |v: &[f64]| exponent((v[1] - v[3]) / v[3], (v[0] - v[2]) / v[2]);
            r.dp_over_p0_avg = through_series(&|v| (v[0] - v[2]) / v[2], &s, *dt, &refs);
            r.dt_over_t0_avg = through_series(&|v| (v[1] - v[3]) / v[3], &s, *dt, &refs);
            r.eq33_avg = through_series(&|v| eq33(x(v), rho_ratio), &s, *dt, &refs);
            // the neutral density ratio exists only where 2 − e^x > 0
            r.neutral_avg =
                through_series(&|v| 2.0 - x(v).exp(), &s, *dt, &refs).filter(|a| a.mean > 0.0);
            if let Some(phi) = phi {
                let v_i = volume(intr.diameter);
                r.f_bn_avg = through_series(
                    &|v| f_bn(x(v), rho_p, phi, g_y, v_i) / weight,
                    &s,
                    *dt,
                    &refs,
                );
            }
        }
        if let (Some(dp), Some(dt)) = (r.dp_over_p0, r.dt_over_t0) {
            let x = exponent(dt, dp);
            r.eq33 = Some(eq33(x, rho_ratio));
            r.neutral_rho_i_over_rho_p = neutral_density_ratio(x);
            if let Some(phi) = phi {
                r.f_bn_over_weight = Some(f_bn(x, rho_p, phi, g_y, volume(intr.diameter)) / weight);
            }
        }
        if let Some(pa) = r.phi_avg {
            r.jing_avg = Some(same_run_bound(&|v| jing(d, v[0], rho_ratio), &[pa], &[]));
            r.archimedes_avg = Some(same_run_bound(&|v| archimedes(v[0], rho_ratio), &[pa], &[]));
        }
        if let Some(phi) = phi {
            r.jing = Some(jing(d, phi, rho_ratio));
            r.archimedes = Some(archimedes(phi, rho_ratio));
            if let (Some(phi_i), Some(i)) = (r.phi_i, r.i_theta) {
                let mu = r
                    .mu_bulk
                    .filter(|m| m.is_finite() && *m > 0.0)
                    .unwrap_or(scene.gravity.theta_deg.to_radians().tan());
                r.vdv_b130 = Some(van_der_vaart(
                    d,
                    phi,
                    phi_i,
                    i,
                    mu,
                    rho_ratio,
                    &VdvSaffman {
                        sigma,
                        ..VdvSaffman::VDV
                    },
                ));
                r.vdv_b93 = Some(van_der_vaart(
                    d,
                    phi,
                    phi_i,
                    i,
                    mu,
                    rho_ratio,
                    &VdvSaffman {
                        sigma,
                        ..VdvSaffman::REFIT
                    },
                ));
                // by propagation: φ, I_θ, μ of the reference run bounded together, φ_I of
                // this run in quadrature (μ = tan θ where the reference has no CG profile
                // counts as exact)
                if let (Some(pa), Some(ia), Some(fa)) = (r.phi_avg, r.i_theta_avg, r.phi_i_avg) {
                    let ma = r.mu_avg.unwrap_or(Average::exact(mu));
                    for (b0, out) in [
                        (VdvSaffman::VDV, &mut r.vdv_b130_avg),
                        (VdvSaffman::REFIT, &mut r.vdv_b93_avg),
                    ] {
                        let sf = VdvSaffman { sigma, ..b0 };
                        *out = Some(same_run_bound(
                            &|v| van_der_vaart(d, v[0], v[3], v[1], v[2], rho_ratio, &sf),
                            &[pa, ia, ma],
                            &[fa],
                        ));
                    }
                }
            }
        }
    }
    Ok(r)
}

/// The report `granlift lift` prints.
pub fn report(r: &LiftResult) -> String {
    let mut s = report_main(r);
    match (&r.delta_p, &r.delta_p_unavailable) {
        (Some(d), _) => s += &super::delta_p::report(d),
        (None, Some(e)) => s += &format!("readings of Eq. (10): not available ({e})\n"),
        (None, None) => {}
    }
    s
}

fn report_main(r: &LiftResult) -> String {
    let o = |v: Option<f64>| v.map(|x| format!("{x:.4}")).unwrap_or_else(|| "-".into());
    let pm = |v: Option<f64>, a: Option<Average>| match (v, a) {
        (Some(v), Some(a)) => format!("{v:.4} ± {:.4}", a.se),
        (v, _) => o(v),
    };
    format!(
        "intruder d_I/d_p = {}, rho_I/rho_p = {}, theta = {} deg, y0 = {} m\n\
         window t = {:.3} .. {:.3} s ({}; flow steady: {})\n\
         F_lift/(m_I g_y) = {:.4} ± {:.4} (over {:.3} s, correlation time {:.4} s, T/tau = {:.0}, resolved: {})\n\
         dP/P0 = {}, dT/T0 = {} (P1 = {:.1} Pa; P0, T0 {}; fixed-point P0 = {} Pa, hydrostatic P0 = {} Pa)\n\
         Eq. (32/33) = {}, Jing = {}, van der Vaart b0=130: {}, b0=93: {} (Σ = {:.4}), Archimedes = {}, φ_I = {}\n",
        r.d_over_dp,
        r.rho_i_over_rho_p,
        r.theta_deg,
        r.y0_m,
        r.window_s[0],
        r.window_s[1],
        r.window_reason,
        r.flow_steady,
        r.lift,
        r.lift_se,
        r.lift_avg_s,
        r.lift_tau_s,
        r.lift_t_over_tau,
        r.lift_resolved,
        pm(r.dp_over_p0, r.dp_over_p0_avg),
        pm(r.dt_over_t0, r.dt_over_t0_avg),
        r.p1_pa,
        if r.p0_basis.is_empty() {
            "(no reference)"
        } else {
            &r.p0_basis
        },
        o(r.p0_pa),
        o(r.p0_hydrostatic_pa),
        pm(r.eq33, r.eq33_avg),
        o(r.jing),
        o(r.vdv_b130),
        o(r.vdv_b93),
        r.vdv_sigma,
        o(r.archimedes),
        o(r.phi_i)
    )
}

/// (F_bn, F_s) points over the intruder weight, and the Eq. (29) fit (a, SE).
pub type FitA = (Vec<(f64, f64)>, Option<(f64, f64)>);

/// The Eq. (29) fit of a over the runs that have F_bn with an SE: F_s = F_bn / a through the
/// origin as a York errors-in-variables fit ([`super::york::fit_through_origin`]; σx = SE of
/// F_bn/(m_I g_y), σy = SE of F_s/(m_I g_y) = `lift_se`, their correlation taken as 0: the
/// tether force and the probe stresses are different observables). Slope b = 1/a,
/// SE(a) = SE(b)/b². Returns the (F_bn, F_s) pairs normalised by the intruder weight and the
/// fit when there are at least two usable points.
pub fn fit_a_over<'a>(rs: impl IntoIterator<Item = &'a LiftResult>) -> FitA {
    let mut pts = Vec::new();
    let mut york = Vec::new();
    for r in rs {
        if let Some(b) = r.f_bn_over_weight {
            pts.push((b, r.spring_over_weight));
            if let Some(a) = r.f_bn_avg {
                york.push(super::york::Point {
                    x: b,
                    y: r.spring_over_weight,
                    sx: a.se,
                    sy: r.lift_se,
                    r: 0.0,
                });
            }
        }
    }
    let fit = super::york::fit_through_origin(&york)
        .filter(|f| f.b != 0.0)
        .map(|f| (1.0 / f.b, f.se_b / (f.b * f.b)));
    (pts, fit)
}
