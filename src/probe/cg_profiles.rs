//! CG profiles along y (paper Fig. 5): at each height a regular n × n grid of CG centres in
//! the periodic x–z plane, averaged over the centres and over time samples.
//!
//! Derived per height: γ̇ = du_x/dy (central differences of the averaged profile) [1/s],
//! I = γ̇ d_p / sqrt(P/ρ_p), μ = |σ_xy| / P.
//!
//! Bagnold fit: u(y) = (2/3) (I_θ/d_p) sqrt(P_b/ρ_p) h_c (1 − (1 − y/h_c)^1.5), the Fig. 5
//! caption's profile with the factor 1/d_p that makes it a velocity (see
//! `tests/reference/README.md`), with y measured from the plate, P_b = ρ_p φ |g_y| h_c the
//! hydrostatic pressure at the plate, fitted in least squares for I_θ over the core
//! (5 d_p above the plate to 5 d_p below h_c).

use super::coarse_grain::{CgFrame, CgValue};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Running sums at one height.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct CgSums {
    pub stress: [[f64; 3]; 3],
    pub contact: [[f64; 3]; 3],
    pub temperature: f64,
    pub phi: f64,
    pub u: [f64; 3],
    /// CG spheres that contained at least one particle centre (for T and u).
    pub occupied: u64,
    /// CG spheres sampled.
    pub count: u64,
}

impl CgSums {
    pub fn add(&mut self, v: &CgValue) {
        let s = v.stress();
        for i in 0..3 {
            for j in 0..3 {
                self.stress[i][j] += s[i][j];
                self.contact[i][j] += v.contact[i][j];
            }
        }
        self.phi += v.phi;
        self.count += 1;
        if v.n > 0 {
            self.temperature += v.temperature;
            self.u[0] += v.u.x;
            self.u[1] += v.u.y;
            self.u[2] += v.u.z;
            self.occupied += 1;
        }
    }
    /// Mean stress [Pa].
    pub fn mean_stress(&self) -> [[f64; 3]; 3] {
        let n = self.count.max(1) as f64;
        let mut s = self.stress;
        for row in s.iter_mut() {
            for v in row.iter_mut() {
                *v /= n;
            }
        }
        s
    }
    pub fn mean_pressure(&self) -> f64 {
        let s = self.mean_stress();
        (s[0][0] + s[1][1] + s[2][2]) / 3.0
    }
    /// Mean T over the spheres that held particles [J]; NaN if none did.
    pub fn mean_temperature(&self) -> f64 {
        if self.occupied == 0 {
            f64::NAN
        } else {
            self.temperature / self.occupied as f64
        }
    }
    pub fn mean_phi(&self) -> f64 {
        self.phi / self.count.max(1) as f64
    }
    /// Mean velocity over the spheres that held particles [m/s]; NaN if none did.
    pub fn mean_u(&self) -> DVec3 {
        if self.occupied == 0 {
            return DVec3::splat(f64::NAN);
        }
        let n = self.occupied as f64;
        DVec3::new(self.u[0] / n, self.u[1] / n, self.u[2] / n)
    }
}

impl CgSums {
    /// The sums added since `mark`.
    pub fn since(&self, mark: &CgSums) -> CgSums {
        let mut d = self.clone();
        for i in 0..3 {
            for j in 0..3 {
                d.stress[i][j] -= mark.stress[i][j];
                d.contact[i][j] -= mark.contact[i][j];
            }
            d.u[i] -= mark.u[i];
        }
        d.temperature -= mark.temperature;
        d.phi -= mark.phi;
        d.occupied -= mark.occupied;
        d.count -= mark.count;
        d
    }
}

/// Centres of an n × n grid in the x–z plane at height y.
pub fn plane_grid(n: usize, lx: f64, lz: f64, y: f64) -> impl Iterator<Item = DVec3> {
    (0..n * n).map(move |k| {
        DVec3::new((k % n) as f64 + 0.5, 0.0, (k / n) as f64 + 0.5)
            * DVec3::new(lx / n as f64, 0.0, lz / n as f64)
            + DVec3::new(0.0, y, 0.0)
    })
}

/// The accumulated CG profiles.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct CgProfiles {
    pub w: f64,
    pub heights: Vec<f64>,
    pub centres: usize,
    pub sums: Vec<CgSums>,
    pub samples: u64,
    pub t_first: f64,
    pub t_last: f64,
}

/// One averaged row with the derived quantities.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CgRow {
    pub y: f64,
    pub p: f64,
    pub sxx: f64,
    pub syy: f64,
    pub szz: f64,
    pub sxy: f64,
    pub temperature: f64,
    pub phi: f64,
    pub ux: f64,
    pub gamma_dot: f64,
    pub inertial: f64,
    pub mu: f64,
}

impl CgProfiles {
    pub fn new(w: f64, heights: Vec<f64>, centres: usize) -> Self {
        let n = heights.len();
        CgProfiles {
            w,
            heights,
            centres,
            sums: vec![CgSums::default(); n],
            ..Default::default()
        }
    }

    /// Add one sample of the frame.
    pub fn sample(&mut self, frame: &CgFrame, t: f64) {
        for (k, &y) in self.heights.iter().enumerate() {
            for c in plane_grid(self.centres, frame.lx, frame.lz, y) {
                let v = frame.at(c, self.w);
                self.sums[k].add(&v);
            }
        }
        if self.samples == 0 {
            self.t_first = t;
        }
        self.t_last = t;
        self.samples += 1;
    }

    /// Averaged rows; `d_p` and `rho_p` for the inertial number.
    pub fn rows(&self, d_p: f64, rho_p: f64) -> Vec<CgRow> {
        let n = self.heights.len();
        let mut rows: Vec<CgRow> = (0..n)
            .map(|k| {
                let s = self.sums[k].mean_stress();
                CgRow {
                    y: self.heights[k],
                    p: self.sums[k].mean_pressure(),
                    sxx: s[0][0],
                    syy: s[1][1],
                    szz: s[2][2],
                    sxy: s[0][1],
                    temperature: self.sums[k].mean_temperature(),
                    phi: self.sums[k].mean_phi(),
                    ux: self.sums[k].mean_u().x,
                    ..Default::default()
                }
            })
            .collect();
        for k in 0..n {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            if b > a {
                rows[k].gamma_dot = (rows[b].ux - rows[a].ux) / (rows[b].y - rows[a].y);
            }
            let p = rows[k].p;
            if p > 0.0 {
                rows[k].inertial = rows[k].gamma_dot.abs() * d_p / (p / rho_p).sqrt();
                rows[k].mu = rows[k].sxy.abs() / p;
            } else {
                rows[k].inertial = f64::NAN;
                rows[k].mu = f64::NAN;
            }
        }
        rows
    }
}

impl crate::probe::block_series::Accumulated for CgProfiles {
    fn samples(&self) -> u64 {
        self.samples
    }
    fn t_last(&self) -> f64 {
        self.t_last
    }
    fn since(&self, mark: &Self) -> Self {
        CgProfiles {
            sums: self
                .sums
                .iter()
                .zip(&mark.sums)
                .map(|(a, b)| a.since(b))
                .collect(),
            samples: self.samples - mark.samples,
            t_first: mark.t_last,
            ..self.clone()
        }
    }
}

/// A row quantity at height `y`, linear between the two rows around it (the first row's
/// below the lowest; `None` above the highest).
pub fn interpolate(rows: &[CgRow], y: f64, f: impl Fn(&CgRow) -> f64) -> Option<f64> {
    let k = rows.iter().position(|r| r.y >= y)?;
    if k == 0 {
        return Some(f(&rows[0]));
    }
    let (a, c) = (&rows[k - 1], &rows[k]);
    Some(f(a) + (y - a.y) / (c.y - a.y) * (f(c) - f(a)))
}

/// The Bagnold profile of a flowing layer: plate at `floor`, surface `h_c` [m], bulk `phi`,
/// |g_y| [m/s²], d_p [m], ρ_p [kg/m³].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bagnold {
    pub floor: f64,
    pub h_c: f64,
    pub phi: f64,
    pub gy: f64,
    pub d_p: f64,
    pub rho_p: f64,
}

impl Bagnold {
    /// P_b = ρ_p φ |g_y| (h_c − floor) [Pa].
    pub fn p_base(&self) -> f64 {
        self.rho_p * self.phi * self.gy.abs() * (self.h_c - self.floor)
    }

    /// u(y)/I_θ [m/s].
    pub fn shape(&self, y: f64) -> f64 {
        let h = self.h_c - self.floor;
        let s = ((y - self.floor) / h).clamp(0.0, 1.0);
        (2.0 / 3.0) / self.d_p
            * (self.p_base() / self.rho_p).sqrt()
            * h
            * (1.0 - (1.0 - s).powf(1.5))
    }

    /// du/dy at y for a given I_θ [1/s].
    pub fn shear_rate(&self, y: f64, i_theta: f64) -> f64 {
        let s = ((y - self.floor) / (self.h_c - self.floor)).clamp(0.0, 1.0);
        i_theta / self.d_p * (self.p_base() / self.rho_p).sqrt() * (1.0 - s).sqrt()
    }

    /// Least-squares I_θ over the core (5 d_p from plate and surface); (I_θ, rms residual).
    pub fn fit(&self, rows: &[CgRow]) -> Option<(f64, f64)> {
        let d = self.d_p;
        let core: Vec<&CgRow> = rows
            .iter()
            .filter(|r| r.y > self.floor + 5.0 * d && r.y < self.h_c - 5.0 * d)
            .collect();
        if core.len() < 3 {
            return None;
        }
        let (mut num, mut den) = (0.0, 0.0);
        for r in core.iter().filter(|r| r.ux.is_finite()) {
            let g = self.shape(r.y);
            num += r.ux * g;
            den += g * g;
        }
        let i = num / den;
        let rms = (core
            .iter()
            .filter(|r| r.ux.is_finite())
            .map(|r| (r.ux - i * self.shape(r.y)).powi(2))
            .sum::<f64>()
            / core.len() as f64)
            .sqrt();
        Some((i, rms))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bagnold_fit_recovers_its_own_profile() {
        let b = Bagnold {
            floor: 0.0,
            h_c: 0.192,
            phi: 0.55,
            gy: 9.81 * 25f64.to_radians().cos(),
            d_p: 0.005,
            rho_p: 2500.0,
        };
        let rows: Vec<CgRow> = (0..80)
            .map(|k| {
                let y = 0.0025 * k as f64;
                CgRow {
                    y,
                    ux: 0.17 * b.shape(y),
                    ..Default::default()
                }
            })
            .collect();
        let (i, rms) = b.fit(&rows).unwrap();
        assert!((i - 0.17).abs() < 1e-12 && rms < 1e-12);
        // the shear rate is the derivative of the profile
        let (y, h) = (0.05, 1e-6);
        let num = 0.17 * (b.shape(y + h) - b.shape(y - h)) / (2.0 * h);
        assert!((num - b.shear_rate(y, 0.17)).abs() < 1e-5 * num);
    }

    #[test]
    fn bagnold_numbers_match_the_reference_tables() {
        // tests/reference/models.json, bagnold.by_P_b."rho_p*0.55*g_y*h_c": P_b = 2347.19 Pa
        // and the dimensionally fixed u at y = 7 d_p = 1.09879 m/s for I = 0.17, θ = 25°
        let b = Bagnold {
            floor: 0.0,
            h_c: 0.192,
            phi: 0.55,
            gy: 9.81 * 25f64.to_radians().cos(),
            d_p: 0.005,
            rho_p: 2500.0,
        };
        assert!((b.p_base() - 2347.192159178998).abs() < 1e-6);
        assert!((0.17 * b.shape(0.035) - 1.0987933033211357).abs() < 1e-9);
        assert!((b.shear_rate(0.035, 0.17) - 29.790819312671463).abs() < 1e-9);
    }
}
