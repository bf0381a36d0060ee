//! The readings of Eq. (10) around a focus particle (the intruder, or in a reference run a bed
//! particle standing in for it): which contacts, which kinetic part and which volume make the
//! pressure P1 at the intruder. See `docs/delta-p.md` for the argument.
//!
//! At one CG centre c and radius w (V_w = 4/3 π w³), with the focus particle F of radius R_F,
//! the pressure is split into parts that add up to Eq. (10) as written (all contacts, V_w):
//! - `pc_bed`: Σ over contacts that do not touch F of (f·r/3) L_in/L / V_w [Pa];
//! - `pc_in`, `pc_out`: the contacts of F, each branch segment (centre of F to the partner's
//!   centre, length L) cut at distance R_F from F's centre, the undeformed contact point:
//!   `pc_in` the part inside F, `pc_out` the partner's part, each (f·r/3) L_in,part/L / V_w;
//! - `pk_bed`: Σ m |u'|²/(3 V_w) over the kinetic particles other than F, u' = u − ū with ū
//!   their mass-weighted mean; `pk_all`: the same with F counted (and in ū);
//! - `phi_focus` = V(F ∩ sphere)/V_w; `t_bed`, `t_all`: Eq. (11) over the same two sets [J].
//!
//! A reading picks contacts (`All` = bed + in + out, `Bed` = bed, `BedSide` = bed + out),
//! a kinetic part (`Bed` or `All`) and a volume (`Sphere`: V_w, or `BedPart`: V_w − V(F ∩
//! sphere), i.e. the sum divided by 1 − φ_F):
//! P = (pc_contacts + pk) / (1 or 1 − φ_F).

use super::coarse_grain::{CgFrame, NO_ID, segment_fraction_in_sphere, sphere_sphere_volume};
pub use crate::scene::schema::reading::{Contacts, Kinetic, Reading, Volume};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The parts of the CG pressure and temperature around a focus particle (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Split {
    pub pc_bed: f64,
    pub pc_in: f64,
    pub pc_out: f64,
    pub pk_bed: f64,
    pub pk_all: f64,
    pub phi_focus: f64,
    pub t_bed: f64,
    pub t_all: f64,
}

impl Split {
    /// The pressure under a reading [Pa].
    pub fn pressure(&self, r: Reading) -> f64 {
        let pc = match r.contacts {
            Contacts::All => self.pc_bed + self.pc_in + self.pc_out,
            Contacts::Bed => self.pc_bed,
            Contacts::BedSide => self.pc_bed + self.pc_out,
        };
        let pk = match r.kinetic {
            Kinetic::Bed => self.pk_bed,
            Kinetic::All => self.pk_all,
        };
        match r.volume {
            Volume::Sphere => pc + pk,
            Volume::BedPart => (pc + pk) / (1.0 - self.phi_focus),
        }
    }

    /// The temperature under a reading's kinetic choice [J].
    pub fn temperature(&self, k: Kinetic) -> f64 {
        match k {
            Kinetic::Bed => self.t_bed,
            Kinetic::All => self.t_all,
        }
    }

    /// Componentwise mean of several splits (NaN parts stay NaN).
    pub fn mean(v: &[Split]) -> Split {
        let n = v.len() as f64;
        let s = |f: fn(&Split) -> f64| v.iter().map(f).sum::<f64>() / n;
        Split {
            pc_bed: s(|x| x.pc_bed),
            pc_in: s(|x| x.pc_in),
            pc_out: s(|x| x.pc_out),
            pk_bed: s(|x| x.pk_bed),
            pk_all: s(|x| x.pk_all),
            phi_focus: s(|x| x.phi_focus),
            t_bed: s(|x| x.t_bed),
            t_all: s(|x| x.t_all),
        }
    }
}

/// Kinetic sums of a particle set: mass, momentum, count.
#[derive(Default)]
struct KinSums {
    m: f64,
    p: DVec3,
    n: usize,
}

impl KinSums {
    fn add(&mut self, m: f64, v: DVec3) {
        self.m += m;
        self.p += m * v;
        self.n += 1;
    }
    /// ū = P/M, the mass-weighted mean velocity (zero for an empty set).
    fn mean_u(&self) -> DVec3 {
        if self.m > 0.0 {
            self.p / self.m
        } else {
            DVec3::ZERO
        }
    }
}

/// The split at centre `c`, radius `w`, around the particle with id `focus` (whose centre
/// need not be at c). A frame without ids, or a focus not in the frame, gives pc_in = pc_out
/// = φ_F = 0 and pk_all = pk_bed.
pub fn split(frame: &CgFrame, c: DVec3, w: f64, focus: u32) -> Split {
    let vw = 4.0 / 3.0 * std::f64::consts::PI * w * w * w;
    let tagged = !frame.particle_id.is_empty();
    let pr = CgFrame::window(
        &frame.particles,
        |p| p.x.y,
        c.y - w - frame.rmax,
        c.y + w + frame.rmax,
    );
    let mut out = Split::default();
    let (mut bed, mut all) = (KinSums::default(), KinSums::default());
    let mut r_focus = 0.0;
    let is_focus = |k: usize| tagged && focus != NO_ID && frame.particle_id[k] == focus;
    for k in pr.clone() {
        let p = &frame.particles[k];
        let x = frame.image(p.x, c);
        let d = (x - c).length();
        let f = is_focus(k);
        if f {
            r_focus = p.radius;
            out.phi_focus = sphere_sphere_volume(w, p.radius, d) / vw;
        }
        if d < w {
            if p.kinetic && !f {
                bed.add(p.mass, p.v);
            }
            if p.kinetic || f {
                all.add(p.mass, p.v);
            }
        }
    }
    // second pass: fluctuations about each set's own mean velocity
    let (ub, ua) = (bed.mean_u(), all.mean_u());
    let (mut eb, mut ea) = (0.0, 0.0);
    for k in pr {
        let p = &frame.particles[k];
        let x = frame.image(p.x, c);
        if (x - c).length() < w {
            let f = is_focus(k);
            if p.kinetic && !f {
                eb += p.mass * (p.v - ub).length_squared();
            }
            if p.kinetic || f {
                ea += p.mass * (p.v - ua).length_squared();
            }
        }
    }
    out.pk_bed = eb / (3.0 * vw);
    out.pk_all = ea / (3.0 * vw);
    // 3/2 T = (1/N) Σ ½ m |u'|²
    out.t_bed = if bed.n > 0 {
        eb / (3.0 * bed.n as f64)
    } else {
        0.0
    };
    out.t_all = if all.n > 0 {
        ea / (3.0 * all.n as f64)
    } else {
        0.0
    };
    let cr = CgFrame::window(
        &frame.contacts,
        |k| k.a.y,
        c.y - w - frame.lmax,
        c.y + w + frame.lmax,
    );
    let ctagged = !frame.contact_ids.is_empty();
    for k in cr {
        let ct = &frame.contacts[k];
        let a = frame.image(ct.a, c);
        let b = a - ct.r;
        let fr = ct.f.dot(ct.r) / (3.0 * vw);
        let ids = if ctagged {
            frame.contact_ids[k]
        } else {
            [NO_ID, NO_ID]
        };
        let len = ct.r.length();
        let focus_end = if focus == NO_ID {
            None
        } else if ids[0] == focus {
            Some(a)
        } else if ids[1] == focus {
            Some(b)
        } else {
            None
        };
        match focus_end {
            None => {
                let frac = segment_fraction_in_sphere(a, b, c, w);
                if frac > 0.0 {
                    out.pc_bed += fr * frac;
                }
            }
            Some(centre) => {
                // cut the branch at distance R_F from the focus centre
                let s = if len > 0.0 {
                    (r_focus / len).min(1.0)
                } else {
                    1.0
                };
                let other = if centre == a { b } else { a };
                let cut = centre + (other - centre) * s;
                let f_in = segment_fraction_in_sphere(centre, cut, c, w) * s;
                let f_out = segment_fraction_in_sphere(cut, other, c, w) * (1.0 - s);
                out.pc_in += fr * f_in;
                out.pc_out += fr * f_out;
            }
        }
    }
    out
}

/// The kinetic bed particle nearest to `c` within `reach` (periodic in x, z): its id and
/// centre (imaged next to c), or `None`. Needs a tagged frame.
pub fn nearest_bed_particle(frame: &CgFrame, c: DVec3, reach: f64) -> Option<(u32, DVec3)> {
    if frame.particle_id.is_empty() {
        return None;
    }
    let pr = CgFrame::window(&frame.particles, |p| p.x.y, c.y - reach, c.y + reach);
    let mut best: Option<(f64, u32, DVec3)> = None;
    for k in pr {
        let p = &frame.particles[k];
        if !p.kinetic || frame.particle_id[k] == NO_ID {
            continue;
        }
        let x = frame.image(p.x, c);
        let d = (x - c).length();
        if d <= reach && best.is_none_or(|b| d < b.0) {
            best = Some((d, frame.particle_id[k], x));
        }
    }
    best.map(|b| (b.1, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::probe::coarse_grain::{CgContact, CgParticle};
    use std::f64::consts::PI;

    fn particle(x: DVec3, radius: f64, v: DVec3, kinetic: bool) -> CgParticle {
        CgParticle {
            x,
            radius,
            mass: 2.0,
            v,
            kinetic,
        }
    }

    /// An intruder (id 0, radius R = 0.2, at the box centre) pressed by six bed particles
    /// (ids 1..=6, radius r = 0.05) along ±x, ±y, ±z, each touching it with force F_k toward
    /// its centre, plus one bed–bed contact between the +x and +y partners. Branch vectors
    /// r = x_a − x_b with a the intruder: r = −(R + r) n_k, f on the intruder = −F_k n_k.
    fn pressed_intruder() -> (CgFrame, [f64; 6], f64) {
        let (rr, r) = (0.2, 0.05);
        let c = DVec3::splat(0.5);
        let dirs = [
            DVec3::X,
            -DVec3::X,
            DVec3::Y,
            -DVec3::Y,
            DVec3::Z,
            -DVec3::Z,
        ];
        let forces = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let mut f = CgFrame {
            lx: 2.0,
            lz: 2.0,
            ..Default::default()
        };
        // the intruder moves (it does not enter the bed kinetic part)
        f.particles
            .push(particle(c, rr, DVec3::new(1.0, 0.0, 0.0), false));
        f.particle_id.push(0);
        for (k, n) in dirs.iter().enumerate() {
            let v = DVec3::new(0.1 * k as f64, 0.0, 0.0);
            f.particles.push(particle(c + (rr + r) * *n, r, v, true));
            f.particle_id.push(k as u32 + 1);
            f.contacts.push(CgContact {
                a: c,
                r: -(rr + r) * *n,
                f: -forces[k] * *n,
            });
            f.contact_ids.push([0, k as u32 + 1]);
        }
        // the +x (id 1) and +y (id 3) partners pressed together with 0.5 N, a = id 1
        let (xa, xb) = (c + (rr + r) * DVec3::X, c + (rr + r) * DVec3::Y);
        let rab = xa - xb;
        f.contacts.push(CgContact {
            a: xa,
            r: rab,
            f: 0.5 * rab.normalize(),
        });
        f.contact_ids.push([1, 3]);
        f.prepare();
        (f, forces, rr + r)
    }

    #[test]
    fn intruder_contacts_in_and_out_match_a_hand_computation() {
        let (f, forces, l) = pressed_intruder();
        let c = DVec3::splat(0.5);
        let (rr, r) = (0.2, 0.05);
        // w = 1.1 L: every branch lies inside; f·r = F_k L for each intruder contact
        let w = 1.1 * l;
        let vw = 4.0 / 3.0 * PI * w * w * w;
        let s = split(&f, c, w, 0);
        let sum_f: f64 = forces.iter().sum();
        let int_in = sum_f * rr / 3.0 / vw; // F_k L × (R/L) per contact
        let int_out = sum_f * r / 3.0 / vw;
        // the bed–bed branch: f·r = 0.5 |r_ab| = 0.5 √2 L, the chord lies inside
        let bed = 0.5 * 2f64.sqrt() * l / 3.0 / vw;
        let tol = 1e-13; // rounding of a few dozen operations
        assert!((s.pc_in - int_in).abs() < tol * int_in, "{s:?}");
        assert!((s.pc_out - int_out).abs() < tol * int_out);
        assert!((s.pc_bed - bed).abs() < tol * bed);
        // the same sum as Eq. (10) as written
        let eq10 = f.at(c, w);
        let p10 = (eq10.contact[0][0] + eq10.contact[1][1] + eq10.contact[2][2]) / 3.0;
        let all = s.pressure(Reading {
            contacts: Contacts::All,
            kinetic: Kinetic::Bed,
            volume: Volume::Sphere,
        }) - s.pk_bed;
        assert!((all - p10).abs() < tol * p10);
        // w = L (partner centres on the edge, as at w = d̄): the radial branches still lie
        // inside in full; the bed–bed chord between two points on the sphere too
        let s1 = split(&f, c, l * (1.0 + 1e-12), 0);
        let v1 = 4.0 / 3.0 * PI * l.powi(3) * (1.0 + 1e-12f64).powi(3);
        assert!((s1.pc_out - sum_f * r / 3.0 / v1).abs() < 1e-9 * s1.pc_out);
        // w = R + r/2: half of each partner's part lies inside, the bed chord at distance
        // L/√2 = 0.177 from the centre lies inside the sphere of 0.225 over a length
        // 2 sqrt(w² − L²/2), of the chord's √2 L
        let w2 = rr + 0.5 * r;
        let v2 = 4.0 / 3.0 * PI * w2 * w2 * w2;
        let s2 = split(&f, c, w2, 0);
        assert!((s2.pc_in - sum_f * rr / 3.0 / v2).abs() < tol * s2.pc_in);
        assert!((s2.pc_out - sum_f * 0.5 * r / 3.0 / v2).abs() < 1e-12 * s2.pc_out);
        let inside = 2.0 * (w2 * w2 - 0.5 * l * l).sqrt() / (2f64.sqrt() * l);
        assert!((s2.pc_bed - bed * vw / v2 * inside).abs() < 1e-12 * s2.pc_bed);
        // the intruder's volume share: (R/w)³ while it lies wholly inside
        assert!((s2.phi_focus - (rr / w2).powi(3)).abs() < 1e-14);
        // readings: bed contacts only; bed side; the bed part of the volume
        let bedonly = s2.pressure(Reading {
            contacts: Contacts::Bed,
            kinetic: Kinetic::Bed,
            volume: Volume::BedPart,
        });
        assert!(
            (bedonly - (s2.pc_bed + s2.pk_bed) / (1.0 - (rr / w2).powi(3))).abs() < 1e-12 * bedonly
        );
        let side = s2.pressure(Reading {
            contacts: Contacts::BedSide,
            kinetic: Kinetic::Bed,
            volume: Volume::Sphere,
        });
        assert!((side - (s2.pc_bed + s2.pc_out + s2.pk_bed)).abs() < 1e-15 * side);
    }

    #[test]
    fn kinetic_part_with_and_without_the_intruder() {
        let (f, _, l) = pressed_intruder();
        let c = DVec3::splat(0.5);
        let w = 1.1 * l;
        let vw = 4.0 / 3.0 * PI * w * w * w;
        let s = split(&f, c, w, 0);
        // bed: six particles of mass 2 at u_x = 0, 0.1, ..., 0.5: ū = 0.25,
        // Σ m (u − ū)² = 2 × 0.175 = 0.35
        let eb = 0.35;
        assert!((s.pk_bed - eb / (3.0 * vw)).abs() < 1e-12 * s.pk_bed);
        assert!((s.t_bed - eb / 18.0).abs() < 1e-12 * s.t_bed);
        // with the intruder (mass 2, u_x = 1): ū = 2.5/7, Σ m (u − ū)² = 2 (Σ u² − 7 ū²)
        let u = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 1.0];
        let ub = u.iter().sum::<f64>() / 7.0;
        let ea: f64 = u.iter().map(|x| 2.0 * (x - ub) * (x - ub)).sum();
        assert!((s.pk_all - ea / (3.0 * vw)).abs() < 1e-12 * s.pk_all);
        assert!((s.t_all - ea / 21.0).abs() < 1e-12 * s.t_all);
        // Eq. (10)'s kinetic part (bed particles, the intruder not kinetic) is pk_bed
        let v = f.at(c, w);
        let k10 = (v.kinetic[0][0] + v.kinetic[1][1] + v.kinetic[2][2]) / 3.0;
        assert!((k10 - s.pk_bed).abs() < 1e-12 * k10);
        assert!((v.temperature - s.t_bed).abs() < 1e-12 * v.temperature);
    }

    #[test]
    fn a_bed_particle_as_focus_is_treated_like_the_intruder() {
        // the deterministic null test: the same configuration with the focus kinetic (a bed
        // particle standing where the intruder was) gives the same contact parts and φ_F,
        // and its bed kinetic part leaves the focus out just as the intruder's does
        let (mut f, _, l) = pressed_intruder();
        let k = f.particle_id.iter().position(|&i| i == 0).unwrap();
        f.particles[k].kinetic = true;
        let c = DVec3::splat(0.5);
        let (a, b) = (split(&f, c, l, 0), pressed_intruder().0);
        let b = split(&b, c, l, 0);
        assert_eq!(a, b);
        // and the nearest bed particle to a point next to it is the focus
        let (id, x) = nearest_bed_particle(&f, c + DVec3::new(0.01, 0.0, 0.0), 0.1).unwrap();
        assert_eq!((id, x), (0, c));
    }

    #[test]
    fn an_untagged_frame_has_no_focus() {
        let (mut f, _, l) = pressed_intruder();
        f.particle_id.clear();
        f.contact_ids.clear();
        let s = split(&f, DVec3::splat(0.5), 1.1 * l, 0);
        assert_eq!((s.pc_in, s.pc_out, s.phi_focus), (0.0, 0.0, 0.0));
        assert!(s.pc_bed > 0.0);
    }

    #[test]
    fn twelve_distinct_readings() {
        let r = Reading::all();
        assert_eq!(r.len(), 12);
        assert_eq!(r[0], Reading::EQ10);
        let mut l: Vec<String> = r.iter().map(|x| x.label()).collect();
        l.sort();
        l.dedup();
        assert_eq!(l.len(), 12);
    }
}
