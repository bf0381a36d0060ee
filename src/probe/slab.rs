//! Slab profiles along y: solid fraction, mean u_x and the weight of material above, from the
//! exact volume of each sphere inside each slab (sphere–slab intersection in closed form),
//! averaged over samples.
//!
//! For a sphere of radius r centred at y_c, the volume between the planes y = a and y = b is
//! V = π [r² u − u³/3] evaluated between u = clamp(a − y_c) and u = clamp(b − y_c), with the
//! clamp to [−r, r]. The weight above a height y is |g_y| Σ ρ V_above / (l_x l_z) [Pa], which in
//! a steady state equals σ_yy (paper Fig. 3a). Only mobile particles count.

use crate::scene::resolve::Model;
use crate::state::State;

/// Volume of the sphere (centre `yc`, radius `r`) between heights `a < b` [m³].
#[inline]
pub fn sphere_slab_volume(yc: f64, r: f64, a: f64, b: f64) -> f64 {
    let f = |u: f64| {
        let u = u.clamp(-r, r);
        std::f64::consts::PI * (r * r * u - u * u * u / 3.0)
    };
    (f(b - yc) - f(a - yc)).max(0.0)
}

/// Accumulated slab samples over the fixed range `[y0, y0 + n_half · bin/2)`.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SlabAccumulator {
    pub bin: f64,
    pub y0: f64,
    /// Half-bins (the weight above is reported at bin centres, which are half-bin edges).
    pub n_half: usize,
    /// Σ over samples of particle volume per half-bin [m³].
    pub vol: Vec<f64>,
    /// Σ over samples of mass per half-bin [kg].
    pub mass: Vec<f64>,
    /// Σ over samples of volume × u_x per half-bin [m⁴/s].
    pub vol_ux: Vec<f64>,
    /// Σ over samples of |g_y| [m/s²] (gravity may change at the end of settling).
    pub gy_sum: f64,
    pub samples: u64,
    /// Time of the first and last sample [s].
    pub t_first: f64,
    pub t_last: f64,
}

/// One row of the averaged profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlabRow {
    /// Bin centre [m].
    pub y: f64,
    pub phi: f64,
    /// Volume-weighted mean u_x [m/s].
    pub ux: f64,
    /// Weight of the material above y per unit area [Pa].
    pub weight_above: f64,
}

impl SlabAccumulator {
    /// A range covering `[y0, y1]` in bins of `bin`.
    pub fn new(bin: f64, y0: f64, y1: f64) -> Self {
        let n_bins = (((y1 - y0) / bin).ceil() as usize).max(1);
        let n_half = 2 * n_bins;
        SlabAccumulator {
            bin,
            y0,
            n_half,
            vol: vec![0.0; n_half],
            mass: vec![0.0; n_half],
            vol_ux: vec![0.0; n_half],
            ..Default::default()
        }
    }

    /// A range for a state: from the lowest particle bottom to 1.5 × the highest top.
    pub fn for_state(bin: f64, st: &State, floor: f64) -> Self {
        let top = (0..st.n())
            .map(|a| st.kin[a].x.y + st.radius[a])
            .fold(floor, f64::max);
        SlabAccumulator::new(bin, floor, floor + 1.5 * (top - floor).max(bin))
    }

    /// Add one sample.
    pub fn sample(&mut self, st: &State, model: &Model, t: f64, gy: f64) {
        let hb = 0.5 * self.bin;
        for a in 0..st.n() {
            let yc = st.kin[a].x.y;
            let r = st.radius[a];
            let rho = model.species[st.species[a] as usize].density;
            let k0 = ((yc - r - self.y0) / hb).floor().max(0.0) as usize;
            let k1 = (((yc + r - self.y0) / hb).floor().max(-1.0) as isize)
                .min(self.n_half as isize - 1);
            if k1 < 0 {
                continue;
            }
            for k in k0..=(k1 as usize) {
                let lo = self.y0 + k as f64 * hb;
                let v = sphere_slab_volume(yc, r, lo, lo + hb);
                self.vol[k] += v;
                self.mass[k] += rho * v;
                self.vol_ux[k] += v * st.kin[a].v.x;
            }
        }
        self.gy_sum += gy.abs();
        if self.samples == 0 {
            self.t_first = t;
        }
        self.t_last = t;
        self.samples += 1;
    }

    /// The averaged rows (bin centres); `area` = l_x l_z.
    pub fn rows(&self, area: f64) -> Vec<SlabRow> {
        let n = self.samples.max(1) as f64;
        let gy = self.gy_sum / n;
        let n_bins = self.n_half / 2;
        // weight above each half-bin edge, from the top
        let mut above = vec![0.0; self.n_half + 1];
        for k in (0..self.n_half).rev() {
            above[k] = above[k + 1] + self.mass[k];
        }
        (0..n_bins)
            .map(|b| {
                let v = self.vol[2 * b] + self.vol[2 * b + 1];
                let vu = self.vol_ux[2 * b] + self.vol_ux[2 * b + 1];
                SlabRow {
                    y: self.y0 + (b as f64 + 0.5) * self.bin,
                    phi: v / (n * area * self.bin),
                    ux: if v > 0.0 { vu / v } else { 0.0 },
                    weight_above: gy * above[2 * b + 1] / (n * area),
                }
            })
            .collect()
    }
}

impl crate::probe::block_series::Accumulated for SlabAccumulator {
    fn samples(&self) -> u64 {
        self.samples
    }
    fn t_last(&self) -> f64 {
        self.t_last
    }
    fn since(&self, mark: &Self) -> Self {
        let minus = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x - y).collect();
        SlabAccumulator {
            vol: minus(&self.vol, &mark.vol),
            mass: minus(&self.mass, &mark.mass),
            vol_ux: minus(&self.vol_ux, &mark.vol_ux),
            gy_sum: self.gy_sum - mark.gy_sum,
            samples: self.samples - mark.samples,
            t_first: mark.t_last,
            ..self.clone()
        }
    }
}

/// Surface height and bulk solid fraction of a profile.
///
/// φ_ref is the median φ of the bins with φ > 0.3 (the dense part). The surface h_c is the
/// highest height where φ falls through φ_ref/2 (linear interpolation). The bulk φ is the mean
/// over bins from 5 d above `floor` to 5 d below h_c (the paper's core region).
pub fn surface_and_bulk(rows: &[SlabRow], floor: f64, d: f64) -> Option<(f64, f64)> {
    let mut dense: Vec<f64> = rows.iter().map(|r| r.phi).filter(|&p| p > 0.3).collect();
    if dense.is_empty() {
        return None;
    }
    dense.sort_by(f64::total_cmp);
    let phi_ref = dense[dense.len() / 2];
    let half = 0.5 * phi_ref;
    let mut h = None;
    for k in (1..rows.len()).rev() {
        if rows[k - 1].phi >= half && rows[k].phi < half {
            let (a, b) = (rows[k - 1], rows[k]);
            h = Some(a.y + (a.phi - half) / (a.phi - b.phi) * (b.y - a.y));
            break;
        }
    }
    let h = h?;
    let core: Vec<f64> = rows
        .iter()
        .filter(|r| r.y > floor + 5.0 * d && r.y < h - 5.0 * d)
        .map(|r| r.phi)
        .collect();
    let phi = if core.is_empty() {
        phi_ref
    } else {
        core.iter().sum::<f64>() / core.len() as f64
    };
    Some((h, phi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slab_volumes_add_up_to_the_sphere() {
        let r = 0.3;
        let total: f64 = (0..40)
            .map(|k| {
                sphere_slab_volume(
                    0.123,
                    r,
                    -1.0 + 0.05 * k as f64,
                    -1.0 + 0.05 * (k + 1) as f64,
                )
            })
            .sum();
        let exact = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        assert!((total - exact).abs() < 1e-14);
        // a hemisphere
        let h = sphere_slab_volume(0.0, r, 0.0, 10.0);
        assert!((h - exact / 2.0).abs() < 1e-15);
    }
}
