//! ΔP/P0 and ΔT/T0 under every reading of Eq. (10) (`src/probe/readings.rs`,
//! `docs/delta-p.md`), from the probe.csv of an intruder run and of its reference run.
//!
//! P1 under a reading: the time mean over the window of the intruder-centred parts combined
//! by that reading. P0 three ways:
//! - `point`: the reference run's Eq. (10) at the fixed grid points at y0 (the probe's
//!   `p_pa`; no particle is singled out there, so every reading gives the same value);
//! - `centred`: the reference run's parts centred on the bed particles nearest to the grid
//!   points, combined by the same reading (like for like with a probe centred on a particle);
//! - `hydrostatic`: ρ_p φ g_y (h_c − y0) from the reference run's φ and h_c (no SE).
//!
//! Every mean carries its SE from the integrated autocorrelation time (`stats::average`, the
//! estimator of every other number; NaN below 32 samples).
//! The intruder and reference runs are independent, so a ratio (P1 − P0)/P0 has
//! SE² = (SE1/P0)² + (P1 SE0/P0²)².

use super::experiment::read_csv;
use crate::probe::readings::{Kinetic, Reading, Split};
use crate::stats::average;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A mean and its standard error (NaN when it cannot be estimated).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Estimate {
    pub value: f64,
    pub se: f64,
}

impl Estimate {
    /// Mean and SE of a series (s sqrt(2τ/N), τ the integrated autocorrelation time in
    /// samples: [`average`] with a unit sample interval).
    pub fn of(x: &[f64]) -> Estimate {
        match average(x, 1.0) {
            Some(a) => Estimate {
                value: a.mean,
                se: a.se,
            },
            None if !x.is_empty() => Estimate {
                value: x.iter().sum::<f64>() / x.len() as f64,
                se: f64::NAN,
            },
            None => Estimate {
                value: f64::NAN,
                se: f64::NAN,
            },
        }
    }

    /// (self − r)/r for independent estimates.
    pub fn relative_to(&self, r: &Estimate) -> Estimate {
        let (a, b) = (self.value, r.value);
        Estimate {
            value: (a - b) / b,
            se: ((self.se / b).powi(2) + (a * r.se / (b * b)).powi(2)).sqrt(),
        }
    }

    /// "v ± se" with `d` decimals.
    pub fn show(&self, d: usize) -> String {
        format!("{:+.*} ± {:.*}", d, self.value, d, self.se)
    }
}

/// One reading at w = d̄.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ReadingResult {
    pub reading: String,
    pub p1_pa: Estimate,
    pub p0_centred_pa: Estimate,
    pub dp_over_p0_point: Estimate,
    pub dp_over_p0_centred: Estimate,
    pub dp_over_p0_hydrostatic: Estimate,
}

/// T with the intruder's kinetic energy left out (`bed`) or counted (`all`), at w_T.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TemperatureResult {
    pub kinetic: String,
    pub t1_j: Estimate,
    pub t0_centred_j: Estimate,
    pub dt_over_t0_point: Estimate,
    pub dt_over_t0_centred: Estimate,
}

/// One point of the w scan for one reading (P0 centred, same reading, same w).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ScanPoint {
    pub w_over_dbar: f64,
    pub reading: String,
    pub p1_pa: Estimate,
    pub p0_centred_pa: Estimate,
    pub dp_over_p0_centred: Estimate,
}

/// Everything `granlift lift` reports about the readings.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DeltaPReport {
    /// The reading and P0 chosen in `docs/delta-p.md`, and ΔP/P0, ΔT/T0 under them.
    pub chosen: String,
    pub dp_over_p0: Estimate,
    pub dt_over_t0: Estimate,
    pub p0_point_pa: Estimate,
    pub t0_point_j: Estimate,
    pub p0_hydrostatic_pa: Option<f64>,
    pub samples_run: usize,
    pub samples_reference: usize,
    pub readings: Vec<ReadingResult>,
    pub temperature: Vec<TemperatureResult>,
    pub scan: Vec<ScanPoint>,
}

impl DeltaPReport {
    /// P0 [Pa] and T0 [J] of the chosen reading: the reference run's CG centred on bed
    /// particles (what `lift` and `sweep.csv` divide by); `None` when the report lacks the
    /// chosen reading or the bed temperature, or either is not finite.
    pub fn chosen_references(&self) -> Option<(Estimate, Estimate)> {
        let p = self.readings.iter().find(|r| r.reading == CHOSEN.label())?;
        let t = self.temperature.iter().find(|t| t.kinetic == "bed")?;
        let ok = |e: &Estimate| e.value.is_finite() && e.se.is_finite() && e.value != 0.0;
        (ok(&p.p0_centred_pa) && ok(&t.t0_centred_j)).then_some((p.p0_centred_pa, t.t0_centred_j))
    }
}

/// The reading chosen from the physics (docs/delta-p.md): Eq. (10) as written.
pub const CHOSEN: Reading = Reading::EQ10;

/// One probe channel's series: the w-scan factors, per sample the parts at each factor and
/// at w_T, and the probe's own P and T.
struct Series {
    scan: Vec<f64>,
    parts: Vec<Vec<Split>>,
    t_parts: Vec<Split>,
    p: Vec<f64>,
    temperature: Vec<f64>,
}

fn load(dir: &Path, d_i: f64, t0: f64, t1: f64) -> Result<Series, String> {
    let path = dir.join("probe.csv");
    let (h, rows) = read_csv(&path)?;
    let col = |n: &str| h.iter().position(|x| x == n);
    let need = |n: &str| col(n).ok_or_else(|| format!("{}: no column {n}", path.display()));
    let (kt, kd, kp, ktt) = (
        need("t_s")?,
        need("d_i_m")?,
        need("p_pa")?,
        need("temperature_j")?,
    );
    let scan: Vec<f64> = h
        .iter()
        .filter_map(|n| {
            n.strip_prefix("ws")?
                .strip_suffix("_pc_bed_pa")?
                .parse()
                .ok()
        })
        .collect();
    if scan.is_empty() {
        return Err(format!(
            "{} has no reading parts (written by an older granlift)",
            path.display()
        ));
    }
    let idx: Vec<[usize; 6]> = scan
        .iter()
        .map(|s| {
            let t = format!("ws{s:.2}");
            Ok([
                need(&format!("{t}_pc_bed_pa"))?,
                need(&format!("{t}_pc_in_pa"))?,
                need(&format!("{t}_pc_out_pa"))?,
                need(&format!("{t}_pk_bed_pa"))?,
                need(&format!("{t}_pk_all_pa"))?,
                need(&format!("{t}_phi_focus"))?,
            ])
        })
        .collect::<Result<_, String>>()?;
    let (tb, ta) = (need("t_bed_j")?, need("t_all_j")?);
    let mut s = Series {
        scan,
        parts: vec![],
        t_parts: vec![],
        p: vec![],
        temperature: vec![],
    };
    for r in &rows {
        let g = |k: usize| r.get(k).copied().unwrap_or(f64::NAN);
        if (g(kd) - d_i).abs() > 1e-9 || g(kt) < t0 || g(kt) > t1 + 1e-12 {
            continue;
        }
        s.parts.push(
            idx.iter()
                .map(|c| Split {
                    pc_bed: g(c[0]),
                    pc_in: g(c[1]),
                    pc_out: g(c[2]),
                    pk_bed: g(c[3]),
                    pk_all: g(c[4]),
                    phi_focus: g(c[5]),
                    ..Default::default()
                })
                .collect(),
        );
        s.t_parts.push(Split {
            t_bed: g(tb),
            t_all: g(ta),
            ..Default::default()
        });
        s.p.push(g(kp));
        s.temperature.push(g(ktt));
    }
    Ok(s)
}

impl Series {
    fn pressure(&self, j: usize, r: Reading) -> Estimate {
        let x: Vec<f64> = self.parts.iter().map(|v| v[j].pressure(r)).collect();
        Estimate::of(&x)
    }
    fn temperature_of(&self, k: Kinetic) -> Estimate {
        let x: Vec<f64> = self.t_parts.iter().map(|v| v.temperature(k)).collect();
        Estimate::of(&x)
    }
    fn factor(&self, s: f64) -> Option<usize> {
        self.scan.iter().position(|x| (x - s).abs() < 1e-9)
    }
}

/// The report for an intruder run folder `run` (samples in `window` [s]) against its
/// reference run folder `reference` (samples in `reference_window`; `granlift lift` takes
/// the whole reference run, which it assumes steady), for an intruder of diameter `d_i` [m].
pub fn evaluate(
    run: &Path,
    reference: &Path,
    d_i: f64,
    window: [f64; 2],
    reference_window: [f64; 2],
    p0_hydrostatic: Option<f64>,
) -> Result<DeltaPReport, String> {
    let s1 = load(run, d_i, window[0], window[1])?;
    let s0 = load(reference, d_i, reference_window[0], reference_window[1])?;
    let p0_point = Estimate::of(&s0.p);
    let t0_point = Estimate::of(&s0.temperature);
    let hydro = p0_hydrostatic.map(|p| Estimate { value: p, se: 0.0 });
    let (j1, j0) = match (s1.factor(1.0), s0.factor(1.0)) {
        (Some(a), Some(b)) => (a, b),
        _ => return Err("the w scan of the probes has no factor 1.0 (w = d̄)".into()),
    };
    let nan = Estimate {
        value: f64::NAN,
        se: f64::NAN,
    };
    let readings: Vec<ReadingResult> = Reading::all()
        .into_iter()
        .map(|r| {
            let p1 = s1.pressure(j1, r);
            let p0c = s0.pressure(j0, r);
            ReadingResult {
                reading: r.label(),
                p1_pa: p1,
                p0_centred_pa: p0c,
                dp_over_p0_point: p1.relative_to(&p0_point),
                dp_over_p0_centred: p1.relative_to(&p0c),
                dp_over_p0_hydrostatic: hydro.map_or(nan, |h| p1.relative_to(&h)),
            }
        })
        .collect();
    let temperature: Vec<TemperatureResult> = [Kinetic::Bed, Kinetic::All]
        .into_iter()
        .map(|k| {
            let t1 = s1.temperature_of(k);
            let t0c = s0.temperature_of(k);
            TemperatureResult {
                kinetic: if k == Kinetic::Bed { "bed" } else { "all" }.into(),
                t1_j: t1,
                t0_centred_j: t0c,
                dt_over_t0_point: t1.relative_to(&t0_point),
                dt_over_t0_centred: t1.relative_to(&t0c),
            }
        })
        .collect();
    let mut scan = vec![];
    for (j, &f) in s1.scan.iter().enumerate() {
        let Some(j0) = s0.factor(f) else { continue };
        for r in Reading::all() {
            let p1 = s1.pressure(j, r);
            let p0c = s0.pressure(j0, r);
            scan.push(ScanPoint {
                w_over_dbar: f,
                reading: r.label(),
                p1_pa: p1,
                p0_centred_pa: p0c,
                dp_over_p0_centred: p1.relative_to(&p0c),
            });
        }
    }
    let chosen = readings
        .iter()
        .find(|r| r.reading == CHOSEN.label())
        .cloned()
        .unwrap_or_default();
    let t_chosen = temperature
        .iter()
        .find(|t| t.kinetic == "bed")
        .cloned()
        .unwrap_or_default();
    Ok(DeltaPReport {
        chosen: format!("{}, P0 centred on bed particles", CHOSEN.label()),
        dp_over_p0: chosen.dp_over_p0_centred,
        dt_over_t0: t_chosen.dt_over_t0_centred,
        p0_point_pa: p0_point,
        t0_point_j: t0_point,
        p0_hydrostatic_pa: p0_hydrostatic,
        samples_run: s1.p.len(),
        samples_reference: s0.p.len(),
        readings,
        temperature,
        scan,
    })
}

/// The table `granlift lift` prints.
pub fn report(d: &DeltaPReport) -> String {
    let mut s = format!(
        "dP/P0 = {}, dT/T0 = {} under the chosen reading ({}; docs/delta-p.md; {} run and {} reference samples)\n",
        d.dp_over_p0.show(4),
        d.dt_over_t0.show(4),
        d.chosen,
        d.samples_run,
        d.samples_reference
    );
    s += &format!(
        "P0 at the fixed point {:.1} ± {:.1} Pa, hydrostatic {}\n",
        d.p0_point_pa.value,
        d.p0_point_pa.se,
        d.p0_hydrostatic_pa
            .map_or("-".into(), |p| format!("{p:.1} Pa"))
    );
    s += "reading (contacts/kinetic/volume)   P1 [Pa]          P0 centred [Pa]   dP/P0 point       dP/P0 centred     dP/P0 hydrostatic\n";
    for r in &d.readings {
        s += &format!(
            "  {:<34} {:>7.1} ± {:<6.1} {:>7.1} ± {:<6.1} {:<17} {:<17} {}\n",
            r.reading,
            r.p1_pa.value,
            r.p1_pa.se,
            r.p0_centred_pa.value,
            r.p0_centred_pa.se,
            r.dp_over_p0_point.show(4),
            r.dp_over_p0_centred.show(4),
            r.dp_over_p0_hydrostatic.show(4)
        );
    }
    for t in &d.temperature {
        s += &format!(
            "  T, kinetic {:<4}: T1 = {:.4e} J, dT/T0 point {}, centred {}\n",
            t.kinetic,
            t.t1_j.value,
            t.dt_over_t0_point.show(4),
            t.dt_over_t0_centred.show(4)
        );
    }
    s += "w scan, dP/P0 centred (w/d-bar:";
    let mut ws: Vec<f64> = d.scan.iter().map(|p| p.w_over_dbar).collect();
    ws.dedup();
    for w in &ws {
        s += &format!(" {w:.2}");
    }
    s += ")\n";
    for r in ["all/bed/sphere", "bedside/bed/bedpart", "bed/bed/sphere"] {
        s += &format!("  {r:<22}");
        for p in d.scan.iter().filter(|p| p.reading == r) {
            s += &format!(" {:+.3}", p.dp_over_p0_centred.value);
        }
        s += "\n";
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratio_error_propagation() {
        let a = Estimate {
            value: 90.0,
            se: 3.0,
        };
        let b = Estimate {
            value: 100.0,
            se: 4.0,
        };
        let r = a.relative_to(&b);
        assert!((r.value + 0.1).abs() < 1e-15);
        // sqrt((3/100)² + (90·4/100²)²) = sqrt(9e-4 + 1.296e-3)
        assert!((r.se - (9e-4f64 + 1.296e-3).sqrt()).abs() < 1e-15);
    }
}
