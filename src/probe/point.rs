//! The point probe of the lift experiment (paper Sec. 3B–C, Fig. 11): pressure with
//! w = d̄ = (d_I + d_p)/2 and granular temperature with w = r_I + d_p, at the intruder's centre
//! every k steps. In an intruder-free reference run the same probe (for each listed d_I) sits
//! at height y0 on an n × n grid of x–z positions per sample (the reference flow is uniform in
//! x and z), so that ΔP = P1 − P0 and ΔT = T1 − T0 compare like with like.
//!
//! Beside Eq. (10) as written (`p_pa`) every sample records the parts of the pressure that
//! make the other readings (`readings.rs`: intruder contacts in or out, kinetic part with or
//! without the intruder, sphere or bed-part volume) at each CG radius w = s d̄ of the scan
//! `w_scan`, and T of the bed with and without the focus at w_T. In an intruder run the focus
//! is the intruder; in a reference run the parts are the mean over the bed particles nearest
//! to the grid points, each centred on its particle and taking the intruder's role (the
//! like-for-like P0 of a probe centred on a particle).

use super::cg_profiles::plane_grid;
use super::coarse_grain::CgFrame;
use super::readings::{Reading, Split, nearest_bed_particle, split};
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
    /// Per sample, the parts of P at each w = s w_P of the scan (focus-centred).
    #[serde(default)]
    pub scan: Vec<Vec<Split>>,
    /// Per sample, the parts at w_T (for T of the bed with and without the focus).
    #[serde(default)]
    pub split_t: Vec<Split>,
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
    /// The CG radii of the scan as multiples s of w_P = d̄.
    #[serde(default)]
    pub w_scan: Vec<f64>,
    /// The reading behind `p_pa` and `temperature_j` (Eq. 10 as written by default).
    #[serde(default)]
    pub reading: Reading,
}

/// The default w scan (the scene's default, `scene::schema`): w/d̄ from 0.9 to 1.3.
pub use crate::scene::schema::W_SCAN;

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
            w_scan: W_SCAN.to_vec(),
            reading: Reading::EQ10,
        }
    }

    /// The same probe with a w scan and a reading.
    pub fn with(mut self, w_scan: &[f64], reading: Reading) -> Self {
        self.w_scan = w_scan.to_vec();
        self.reading = reading;
        self
    }

    /// Sample at `at` (the intruders' centres and ids: one, or a lattice's, whose readings are
    /// averaged per sample) or, if `None`, on the reference grid at height y.
    pub fn sample(&mut self, frame: &CgFrame, t: f64, at: Option<&[(DVec3, u32)]>) {
        let pts: Vec<DVec3> = match at {
            Some(a) => a.iter().map(|p| p.0).collect(),
            None => plane_grid(self.centres, frame.lx, frame.lz, self.y).collect(),
        };
        // the focus-centred points: the intruders, or the bed particle nearest to each grid
        // point (within 2 largest radii; a dense bed always has one)
        let foci: Vec<(DVec3, u32)> = match at {
            Some(a) => a.to_vec(),
            None => pts
                .iter()
                .filter_map(|c| nearest_bed_particle(frame, *c, 4.0 * frame.rmax))
                .map(|(id, x)| (x, id))
                .collect(),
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
            let parts = |w: f64| -> Split {
                let v: Vec<Split> = foci.iter().map(|&(c, id)| split(frame, c, w, id)).collect();
                if v.is_empty() {
                    Split {
                        pc_bed: f64::NAN,
                        ..Default::default()
                    }
                } else {
                    Split::mean(&v)
                }
            };
            let scan: Vec<Split> = self.w_scan.iter().map(|s| parts(s * ch.w_p)).collect();
            let st = parts(ch.w_t);
            let (mut p, mut tt) = (p / n, tt / n);
            // an intruder run under another reading than Eq. (10) as written
            if at.is_some() && self.reading != Reading::EQ10 {
                let v: Vec<Split> = foci
                    .iter()
                    .map(|&(c, id)| split(frame, c, ch.w_p, id))
                    .collect();
                p = Split::mean(&v).pressure(self.reading);
                tt = st.temperature(self.reading.kinetic);
            }
            ch.t.push(t);
            let c0 = pts[0];
            ch.centre.push([c0.x, c0.y, c0.z]);
            ch.p.push(p);
            ch.temperature.push(tt);
            ch.syy.push(syy / n);
            ch.phi.push(phi / n);
            ch.scan.push(scan);
            ch.split_t.push(st);
        }
    }

    /// The text of `probe.csv`: the `#` header (parameters, column meanings) and the rows.
    pub fn csv(&self, scene: &str, intruder_run: bool) -> String {
        let mut s = format!(
            "# granlift {} point probe, scene {scene}\n# {}\n",
            env!("CARGO_PKG_VERSION"),
            crate::output::provenance::Provenance::current().header_line()
        );
        s += "# P with CG radius w_P = (d_I + d_p)/2, T with w_T = r_I + d_p (paper Sec. 2.2);\n";
        s += if intruder_run {
            "# centred on the intruder each sample\n"
        } else {
            "# reference run: mean over a 4 x 4 grid of centres at height y per sample\n"
        };
        s += &format!(
            "# p_pa, temperature_j: reading {} (contacts/kinetic/volume, docs/delta-p.md); syy_pa, phi: Eq. (10) as written, sphere volume\n",
            self.reading.label()
        );
        s += "# the parts of the readings (docs/delta-p.md), each over the CG sphere volume V_w = 4/3 pi w^3 at w = s w_P for s in the scan:\n";
        s += "#   ws<s>_pc_bed_pa: contacts not touching the focus; ws<s>_pc_in_pa, ws<s>_pc_out_pa: the focus's contacts, branch inside the focus / on the partner's side of the undeformed contact point;\n";
        s += "#   ws<s>_pk_bed_pa, ws<s>_pk_all_pa: kinetic pressure of the bed particles without / with the focus (u' about each set's mean); ws<s>_phi_focus: V(focus in sphere)/V_w;\n";
        s += "#   P(reading) = (pc_bed [+ pc_in + pc_out: all | + pc_out: bedside] + pk_bed|pk_all) / (1 | 1 - phi_focus: bedpart)\n";
        s += "#   t_bed_j, t_all_j: Eq. (11) at w_T over the bed particles without / with the focus\n";
        s += if intruder_run {
            "# focus: the intruder\n"
        } else {
            "# focus: in each sample the bed particle nearest to each grid point, the sphere centred on it (parts averaged over the grid)\n"
        };
        let tags: Vec<String> = self.w_scan.iter().map(|s| format!("ws{s:.2}")).collect();
        let mut cols = String::from("t_s,d_i_m,x_m,y_m,z_m,p_pa,temperature_j,syy_pa,phi");
        for t in &tags {
            for part in [
                "pc_bed_pa",
                "pc_in_pa",
                "pc_out_pa",
                "pk_bed_pa",
                "pk_all_pa",
                "phi_focus",
            ] {
                cols += &format!(",{t}_{part}");
            }
        }
        cols += ",t_bed_j,t_all_j";
        s += &format!("# columns: {}\n", cols.replace(',', ", "));
        s += &cols;
        s += "\n";
        for ch in &self.channels {
            for k in 0..ch.t.len() {
                s += &format!(
                    "{:.10e},{:e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                    ch.t[k],
                    ch.d_i,
                    ch.centre[k][0],
                    ch.centre[k][1],
                    ch.centre[k][2],
                    ch.p[k],
                    ch.temperature[k],
                    ch.syy[k],
                    ch.phi[k]
                );
                for j in 0..self.w_scan.len() {
                    let x = ch
                        .scan
                        .get(k)
                        .and_then(|v| v.get(j))
                        .copied()
                        .unwrap_or(Split {
                            pc_bed: f64::NAN,
                            pc_in: f64::NAN,
                            pc_out: f64::NAN,
                            pk_bed: f64::NAN,
                            pk_all: f64::NAN,
                            phi_focus: f64::NAN,
                            ..Default::default()
                        });
                    s += &format!(
                        ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                        x.pc_bed, x.pc_in, x.pc_out, x.pk_bed, x.pk_all, x.phi_focus
                    );
                }
                let t = ch.split_t.get(k).copied().unwrap_or(Split {
                    t_bed: f64::NAN,
                    t_all: f64::NAN,
                    ..Default::default()
                });
                s += &format!(",{:.9e},{:.9e}\n", t.t_bed, t.t_all);
            }
        }
        s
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::probe::coarse_grain::{CgContact, CgParticle};
    use crate::probe::readings::{Contacts, Kinetic, Volume};

    /// A 5 × 5 × 5 cubic lattice of slightly overlapping spheres (radius 0.0505, spacing 0.1)
    /// with contact forces along every lattice bond and deterministic velocities; ids 0..125.
    fn lattice() -> (CgFrame, DVec3, u32) {
        let mut f = CgFrame {
            lx: 2.0,
            lz: 2.0,
            ..Default::default()
        };
        let x0 = DVec3::new(0.8, 0.3, 0.8);
        let idx = |i: usize, j: usize, k: usize| (i * 25 + j * 5 + k) as u32;
        for i in 0..5 {
            for j in 0..5 {
                for k in 0..5 {
                    let id = idx(i, j, k);
                    let x = x0 + 0.1 * DVec3::new(i as f64, j as f64, k as f64);
                    let v = DVec3::new((id % 7) as f64 * 0.1, (id % 3) as f64 * 0.05, 0.0);
                    f.particles.push(CgParticle {
                        x,
                        radius: 0.0505,
                        mass: 1.0,
                        v,
                        kinetic: true,
                    });
                    f.particle_id.push(id);
                    for (di, dj, dk) in [(1, 0, 0), (0, 1, 0), (0, 0, 1)] {
                        let (i2, j2, k2) = (i + di, j + dj, k + dk);
                        if i2 < 5 && j2 < 5 && k2 < 5 {
                            let xb = x0 + 0.1 * DVec3::new(i2 as f64, j2 as f64, k2 as f64);
                            let r = x - xb;
                            // compressive: f on a along r, 1 + (id mod 5) N
                            f.contacts.push(CgContact {
                                a: x,
                                r,
                                f: (1.0 + (id % 5) as f64) * r.normalize(),
                            });
                            f.contact_ids.push([id, idx(i2, j2, k2)]);
                        }
                    }
                }
            }
        }
        f.prepare();
        // the lattice's middle particle
        (f, x0 + DVec3::splat(0.2), idx(2, 2, 2))
    }

    #[test]
    fn the_intruder_path_and_the_reference_path_agree_on_a_bed_particle() {
        let (frame, x, id) = lattice();
        let d_p = 0.1;
        // the reference path: a 1 × 1 grid at height x.y puts its point at (l/2, y, l/2),
        // here not on the particle: shift the frame's box so that it is
        let mut frame = frame;
        frame.lx = 2.0 * x.x;
        frame.lz = 2.0 * x.z;
        let mut reference = PointProbe::new(&[d_p], d_p, x.y, 1);
        reference.sample(&frame, 0.0, None);
        // the intruder path, centred on the same particle as if it were the intruder
        let mut intruder = PointProbe::new(&[d_p], d_p, x.y, 1);
        intruder.sample(&frame, 0.0, Some(&[(x, id)]));
        let (a, b) = (&reference.channels[0], &intruder.channels[0]);
        assert_eq!(a.scan, b.scan, "the same parts at every w of the scan");
        assert_eq!(a.split_t, b.split_t);
        assert_eq!(a.p, b.p, "Eq. (10) at the same point");
        // the parts add up to Eq. (10) as written (rounding of a few hundred terms); at a
        // bed particle Eq. (10)'s kinetic part counts that particle: kinetic `All`
        let j = W_SCAN.iter().position(|s| *s == 1.0).unwrap();
        let p = b.scan[0][j].pressure(Reading {
            kinetic: Kinetic::All,
            ..Reading::EQ10
        });
        assert!((p - b.p[0]).abs() < 1e-12 * b.p[0], "{p} {}", b.p[0]);
        // the centre particle's contacts lie wholly inside at w = d_p
        assert!(b.scan[0][j].pc_in > 0.0 && b.scan[0][j].pc_out > 0.0);
        // another reading in an intruder run changes p_pa to that reading
        let other = Reading {
            contacts: Contacts::BedSide,
            kinetic: Kinetic::All,
            volume: Volume::BedPart,
        };
        let mut o = PointProbe::new(&[d_p], d_p, x.y, 1).with(&W_SCAN, other);
        o.sample(&frame, 0.0, Some(&[(x, id)]));
        assert_eq!(o.channels[0].p[0], b.scan[0][j].pressure(other));
        assert_eq!(o.channels[0].temperature[0], b.split_t[0].t_all);
        // and the CSV carries every part, named by its scan factor
        let text = intruder.csv("lattice", true);
        let head = text.lines().find(|l| !l.starts_with('#')).unwrap();
        assert_eq!(head.split(',').count(), 9 + 6 * W_SCAN.len() + 2);
        assert!(head.contains("ws1.00_pc_in_pa") && head.contains("t_all_j"));
    }
}
