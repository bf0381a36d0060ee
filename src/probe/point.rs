//! The point probe of the lift experiment (paper Sec. 3B–C, Fig. 11): pressure with
//! w = d̄ = (d_I + d_p)/2 and granular temperature with w = r_I + d_p, at the intruder's centre
//! every k steps. In an intruder-free reference run the same probe (for each listed d_I) sits
//! at height y0 on an n × n grid of x–z positions per sample (the reference flow is uniform in
//! x and z), so that ΔP = P1 − P0 and ΔT = T1 − T0 compare like with like.

use super::cg_profiles::plane_grid;
use super::coarse_grain::CgFrame;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The CG radii of the probe for an intruder of diameter `d_i` in a bed of `d_p` [m]:
/// (w_P, w_T) = ((d_I + d_p)/2, d_I/2 + d_p).
pub fn probe_radii(d_i: f64, d_p: f64) -> (f64, f64) {
    (0.5 * (d_i + d_p), 0.5 * d_i + d_p)
}

/// One probe channel (one intruder size).
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct Channel {
    pub d_i: f64,
    pub w_p: f64,
    pub w_t: f64,
    /// Time, probe centre (x, y, z), P [Pa], T [J], σ_yy [Pa], φ (with w_P) per sample.
    pub t: Vec<f64>,
    pub centre: Vec<[f64; 3]>,
    pub p: Vec<f64>,
    pub temperature: Vec<f64>,
    pub syy: Vec<f64>,
    pub phi: Vec<f64>,
}

impl Channel {
    pub fn mean_p(&self) -> f64 {
        mean(&self.p)
    }
    pub fn mean_t(&self) -> f64 {
        mean(&self.temperature)
    }
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// The point probe: one channel per intruder size.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct PointProbe {
    pub channels: Vec<Channel>,
    /// Centres per sample in a reference run (n × n); 1 in an intruder run.
    pub centres: usize,
    pub y: f64,
}

impl PointProbe {
    pub fn new(diameters: &[f64], d_p: f64, y: f64, centres: usize) -> Self {
        let channels = diameters
            .iter()
            .map(|&d| {
                let (w_p, w_t) = probe_radii(d, d_p);
                Channel {
                    d_i: d,
                    w_p,
                    w_t,
                    ..Default::default()
                }
            })
            .collect();
        PointProbe {
            channels,
            centres,
            y,
        }
    }

    /// Sample at `at` (the intruder centre) or, if `None`, on the reference grid at height y.
    pub fn sample(&mut self, frame: &CgFrame, t: f64, at: Option<DVec3>) {
        let pts: Vec<DVec3> = match at {
            Some(c) => vec![c],
            None => plane_grid(self.centres, frame.lx, frame.lz, self.y).collect(),
        };
        for ch in &mut self.channels {
            let (mut p, mut tt, mut syy, mut phi) = (0.0, 0.0, 0.0, 0.0);
            for c in &pts {
                let vp = frame.at(*c, ch.w_p);
                let vt = frame.at(*c, ch.w_t);
                p += vp.pressure();
                syy += vp.stress()[1][1];
                phi += vp.phi;
                tt += vt.temperature;
            }
            let n = pts.len() as f64;
            ch.t.push(t);
            let c0 = pts[0];
            ch.centre.push([c0.x, c0.y, c0.z]);
            ch.p.push(p / n);
            ch.temperature.push(tt / n);
            ch.syy.push(syy / n);
            ch.phi.push(phi / n);
        }
    }
}

/// Histogram of `values` with bins of `width` starting at a multiple of it: (bin lower edges,
/// counts), plus the modal bin centre.
pub fn histogram(values: &[f64], width: f64) -> (Vec<f64>, Vec<u64>, f64) {
    if values.is_empty() {
        return (vec![], vec![], f64::NAN);
    }
    let lo = (values.iter().copied().fold(f64::INFINITY, f64::min) / width).floor() * width;
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let n = (((hi - lo) / width).floor() as usize + 1).min(100_000);
    let mut counts = vec![0u64; n];
    for &v in values {
        let k = (((v - lo) / width).floor() as usize).min(n - 1);
        counts[k] += 1;
    }
    let edges: Vec<f64> = (0..n).map(|k| lo + k as f64 * width).collect();
    let kmax = counts
        .iter()
        .enumerate()
        .max_by_key(|(_, c)| **c)
        .map(|(k, _)| k)
        .unwrap_or(0);
    (edges, counts, lo + (kmax as f64 + 0.5) * width)
}
