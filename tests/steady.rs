//! `granlift steady`: the drift of a thermo series and its SE, on synthetic series with a
//! known answer (AR(1) noise, τ = Δt (1 + φ)/(2 (1 − φ)) = 0.45 s at φ = 0.8, Δt = 0.1 s, so a
//! 5 s window spans 11 correlation times), and the command on a written thermo.csv.

use granlift::app::steady::analyse;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::path::PathBuf;
use std::process::Command;

const DT: f64 = 0.1;

/// AR(1) noise of unit stationary variance.
fn ar1(n: usize, phi: f64, rng: &mut Pcg64) -> Vec<f64> {
    let s = (1.0 - phi * phi).sqrt();
    let mut x = vec![0.0; n];
    let mut v: f64 = gauss(rng);
    for e in x.iter_mut() {
        v = phi * v + s * gauss(rng);
        *e = v;
    }
    x
}

fn gauss(rng: &mut Pcg64) -> f64 {
    // Box–Muller
    let (u, w): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * w).cos()
}

/// (t, [u_x, KE]) of `f(t)` plus noise of size `sigma`, 0 ≤ t < `t_end`.
fn series(
    t_end: f64,
    f: impl Fn(f64) -> f64,
    sigma: f64,
    seed: u64,
) -> (Vec<f64>, Vec<(String, Vec<f64>)>) {
    let n = (t_end / DT).round() as usize;
    let mut rng = Pcg64::seed_from_u64(seed);
    let t: Vec<f64> = (0..n).map(|k| k as f64 * DT).collect();
    let nu = ar1(n, 0.8, &mut rng);
    let nk = ar1(n, 0.8, &mut rng);
    let ux = t.iter().zip(&nu).map(|(t, e)| f(*t) + sigma * e).collect();
    // KE ∝ u_x² roughly; its own noise
    let ke = t
        .iter()
        .zip(&nk)
        .map(|(t, e)| 5.0 * f(*t).powi(2) + 5.0 * sigma * e)
        .collect();
    (
        t,
        vec![("mean_ux_m_s".into(), ux), ("kinetic_energy_j".into(), ke)],
    )
}

#[test]
fn a_flat_series_is_steady_from_its_start() {
    let (t, c) = series(60.0, |_| 3.0, 0.01, 1);
    let st = analyse(&t, &c, DT, 0.0, 5.0).unwrap();
    assert_eq!(st.series[0].windows.len(), 12);
    assert!(st.steady_from.is_some());
    let tr = st.series[0].tails[0].unwrap();
    assert!(tr.slope.abs() < 3.0 * tr.se, "{tr:?}");
    for w in &st.series[0].windows {
        assert!(w.t_over_tau > 5.0, "{w:?}");
    }
}

#[test]
fn a_linear_drift_is_measured_and_not_steady() {
    // 0.3 % per second, as the developed chute25 flow at 24–35 s
    let b = 0.003 * 3.0;
    let (t, c) = series(60.0, |t| 3.0 + b * t, 0.01, 2);
    let st = analyse(&t, &c, DT, 0.0, 5.0).unwrap();
    assert_eq!(st.steady_from, None);
    let tr = st.series[0].tails[0].unwrap();
    assert!((tr.slope - b).abs() < 3.0 * tr.se, "{tr:?} against {b}");
    assert!(tr.slope > 10.0 * tr.se, "the drift is resolved: {tr:?}");
}

#[test]
fn an_exponential_approach_is_steady_once_the_drift_falls_below_its_error() {
    // u = 3 + 0.3 exp(−t/8): drift 0.3/8 e^(−t/8) per s; the noise SE of a 5 s window mean is
    // about 0.01 sqrt(2 · 0.45/50) = 1.3e-3, so the trend over the tail is lost in it some
    // tens of seconds in
    let (t, c) = series(90.0, |t| 3.0 + 0.3 * (-t / 8.0).exp(), 0.01, 3);
    let st = analyse(&t, &c, DT, 0.0, 5.0).unwrap();
    let from = st.steady_from.expect("steady at the end");
    assert!(from > 10.0 && from < 75.0, "steady from {from}");
    // the early drift is negative and resolved
    let tr = st.series[0].tails[0].unwrap();
    assert!(tr.slope < -3.0 * tr.se, "{tr:?}");
}

/// The quoted SE of the drift is honest: over many flat replicas drift/SE has the variance of
/// a t distribution with ν = 12 − 2 windows, ν/(ν − 2) = 1.25, or less where the windows'
/// own SEs set the error (sampling error of the variance over 400 replicas: about 0.1).
#[test]
fn the_drift_error_is_calibrated_on_correlated_noise() {
    let mut z = vec![];
    for seed in 0..400 {
        let (t, c) = series(60.0, |_| 3.0, 0.01, 100 + seed);
        let st = analyse(&t, &c, DT, 0.0, 5.0).unwrap();
        let tr = st.series[0].tails[0].unwrap();
        z.push(tr.slope / tr.se);
    }
    let n = z.len() as f64;
    let var = z.iter().map(|v| v * v).sum::<f64>() / n;
    assert!((0.8..1.5).contains(&var), "var(drift/SE) = {var}");
}

fn write_thermo(dir: &std::path::Path, t_end: f64, seed: u64) {
    let (t, c) = series(t_end, |_| 3.0, 0.01, seed);
    let mut s = String::from(
        "# granlift thermo (synthetic)\nstep,t_s,kinetic_energy_j,mean_ux_m_s,contacts,max_overlap_over_d\n",
    );
    for (k, tk) in t.iter().enumerate() {
        s += &format!(
            "{},{tk:e},{:e},{:e},100,0.01\n",
            k * 10000,
            c[1].1[k],
            c[0].1[k]
        );
    }
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("thermo.csv"), s).unwrap();
}

fn granlift(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granlift"))
        .args(args)
        .output()
        .expect("granlift runs")
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("granlift-steady-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn the_command_writes_steady_csv_and_refuses_bad_input() {
    let d = tmp("cli");
    write_thermo(&d, 30.0, 7);
    let o = granlift(&["steady", d.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the verdict (either; the criterion itself is tested above) and both series
    assert!(
        out.contains("steady from t = ") || out.contains("not steady"),
        "{out}"
    );
    assert!(out.contains("mean_ux_m_s\n") && out.contains("kinetic_energy_j\n"));
    let csv = std::fs::read_to_string(d.join("steady.csv")).unwrap();
    assert!(csv.starts_with("# granlift"));
    // a table of numbers the strict reader reads: 6 windows, both series
    let tab = granlift::output::reader::Table::read(&d.join("steady.csv")).unwrap();
    assert_eq!(tab.rows.len(), 6);
    assert_eq!(tab.column("t0_s").unwrap()[1], 5.0);
    for c in [
        "ux_mean",
        "ux_se",
        "ke_tail_slope_per_s",
        "ke_tail_chi2_per_dof",
    ] {
        assert!(tab.has(c), "{c}");
    }
    let se = tab.column("ux_se").unwrap();
    assert!(se.iter().all(|s| *s > 0.0 && s.is_finite()));
    // `granlift plot` draws the development from it
    let o = granlift(&["plot", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(d.join("fig_steady_ux.svg")).unwrap();
    assert!(svg.contains("window means") && svg.contains("mean u_x [m/s]"));

    // a window too short for an SE
    let o = granlift(&["steady", d.to_str().unwrap(), "--window", "1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("fewer than the 32"));
    // too little data for a trend
    let o = granlift(&["steady", d.to_str().unwrap(), "--from", "10"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("a trend needs 5"));
    // no thermo.csv
    let e = tmp("none");
    std::fs::create_dir_all(&e).unwrap();
    let o = granlift(&["steady", e.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("thermo.csv"));
    // --from before the series
    let o = granlift(&["steady", d.to_str().unwrap(), "--from=-3"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("outside the thermo series"));
    // a NaN names its line (data row 4 is line 6: one comment line, the header)
    let good = std::fs::read_to_string(d.join("thermo.csv")).unwrap();
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let mut f: Vec<String> = lines[5].split(',').map(String::from).collect();
    f[3] = "NaN".into();
    lines[5] = f.join(",");
    std::fs::write(d.join("thermo.csv"), lines.join("\n") + "\n").unwrap();
    let o = granlift(&["steady", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("thermo.csv:6: mean_ux_m_s is NaN"), "{err}");
    std::fs::write(d.join("thermo.csv"), good).unwrap();
    // a corrupt row names its line
    let mut text = std::fs::read_to_string(d.join("thermo.csv")).unwrap();
    text = text.replacen("100,0.01\n", "100,zz\n", 1);
    std::fs::write(d.join("thermo.csv"), text).unwrap();
    let o = granlift(&["steady", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("thermo.csv:3:"));
    let _ = std::fs::remove_dir_all(&d);
    let _ = std::fs::remove_dir_all(&e);
}

/// The steadiness criterion on flat series: two tests at 2 SE on the whole span should call
/// about 90 % of replicas steady from the first window, and almost none "not steady"
/// (binomial SE over 300 replicas: 2 %).
#[test]
fn a_flat_series_is_called_steady_from_its_start_nine_times_in_ten() {
    let (mut first, mut never) = (0, 0);
    for seed in 0..300 {
        let (t, c) = series(60.0, |_| 3.0, 0.01, 1000 + seed);
        match analyse(&t, &c, DT, 0.0, 5.0).unwrap().steady_from {
            Some(0.0) => first += 1,
            None => never += 1,
            _ => {}
        }
    }
    assert!(first >= 240, "steady from the start in {first} of 300");
    assert!(never <= 9, "not steady in {never} of 300");
}
