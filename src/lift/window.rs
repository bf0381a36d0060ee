//! The averaging window of an intruder run, chosen once for `lift` and the adaptive stop:
//! from the averaging start (`output.profiles.start`), or later where MSER finds the flow's
//! kinetic energy, its mean u_x or the spring force not yet steady.

use crate::output::reader::Table;
use crate::stats::mser;
use std::path::Path;

/// The time from which a thermo quantity is steady (MSER), and whether it is.
fn steady_from(t: &[f64], x: &[f64]) -> (f64, bool) {
    let (k, ok) = mser(x);
    (t.get(k).copied().unwrap_or(0.0), ok)
}

/// The averaging window of an intruder run as `lift` chooses it, and the tether series.
pub struct AveragingWindow {
    /// Its start [s]: the averaging start (`output.profiles.start`), or later where MSER finds
    /// the kinetic energy, the mean u_x or the spring force not yet steady.
    pub t0: f64,
    pub reason: String,
    /// Whether MSER finds the kinetic energy and the mean u_x steady.
    pub flow_steady: bool,
    /// `tether.csv`'s times [s] and spring forces F_s,y [N] from the averaging start.
    pub t: Vec<f64>,
    pub spring: Vec<f64>,
}

/// The window `lift` averages over (from the run's `thermo.csv` and `tether.csv` as written);
/// the adaptive stop uses the same, so that a case stops only when the average `lift` will
/// quote has reached its target.
pub fn averaging_window(
    dir: &Path,
    scene: &crate::scene::Scene,
) -> Result<AveragingWindow, String> {
    // steady state of the flow and of the spring
    let thermo = Table::read(&dir.join("thermo.csv"))?;
    let t = thermo.column("t_s")?;
    let (ke, ux) = (
        thermo.column("kinetic_energy_j")?,
        thermo.column("mean_ux_m_s")?,
    );
    let start = scene
        .output
        .profiles
        .start
        .unwrap_or(0.5 * scene.time.duration);
    let in_run = |x: &[f64]| -> (Vec<f64>, Vec<f64>) {
        let k: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= start).collect();
        (
            k.iter().map(|&i| t[i]).collect(),
            k.iter().map(|&i| x[i]).collect(),
        )
    };
    let (tk, kk) = in_run(&ke);
    let (tu, uu) = in_run(&ux);
    let (t_ke, ok_ke) = steady_from(&tk, &kk);
    let (t_ux, ok_ux) = steady_from(&tu, &uu);
    let tether = Table::read(&dir.join("tether.csv"))?;
    let ts = tether.column("t_s")?;
    let fs = tether.column("spring_force_n")?;
    let sel: Vec<usize> = (0..ts.len()).filter(|&i| ts[i] >= start).collect();
    let (t_s_all, f_s_all): (Vec<f64>, Vec<f64>) = (
        sel.iter().map(|&i| ts[i]).collect(),
        sel.iter().map(|&i| fs[i]).collect(),
    );
    let (t_spring, _) = steady_from(&t_s_all, &f_s_all);
    let t0 = start.max(t_ke).max(t_ux).max(t_spring);
    let reason = format!(
        "start {start:.3} s; MSER steady from: KE {t_ke:.3} s, mean u_x {t_ux:.3} s, spring force {t_spring:.3} s"
    );
    Ok(AveragingWindow {
        t0,
        reason,
        flow_steady: ok_ke && ok_ux,
        t: t_s_all,
        spring: f_s_all,
    })
}
