//! Coarse graining with the Heaviside sphere of the paper (Section 2.2, Eq. 10–11).
//!
//! Φ(R) = H(w − |R|) / (4/3 π w³) [1/m³], w the CG radius [m].
//!
//! **Stress** (compression positive; MercuryCG's convention):
//! σ_ij(r) = Σ_contacts f_ab,i r_ab,j ∫₀¹ Φ(r − r_a + s r_ab) ds + Σ_α m_α u'_α,i u'_α,j Φ(r − r_α)  [Pa]
//! with f_ab the force on a from b [N], r_ab = r_a − r_b [m] (for a wall contact: from the contact
//! point to r_a), summed over unordered contacts. This is the paper's Eq. (10) with the sign
//! that makes P = tr(σ)/3 positive under compression: Eq. (10) as printed has the mechanical
//! (tension-positive) sign, −½ Σ_{α,β} f ⊗ r ∫Φ, whose ordered double sum counts each contact
//! twice. The line integral is exact: ∫₀¹ Φ ds = (fraction of the branch segment inside the
//! sphere) / V_w, from the closed-form segment–sphere intersection.
//! The kinetic part uses u'_α = u_α − ū, ū the mass-weighted mean velocity of the particles
//! whose centres lie in the sphere.
//!
//! **Granular temperature**, Eq. (11): 3/2 T = (1/N) Σ ½ m_α |u'_α|² over the N particles with
//! centres in the sphere [J].
//!
//! **Solid fraction**: particle volume inside the sphere (exact sphere–sphere lens volumes) over
//! V_w.
//!
//! Periodic images in x and z: each particle and segment is taken at its image nearest to the
//! CG centre (unique while w + d_max < l/2, which the validation ensures).

use glam::DVec3;

/// Fraction of the segment from `a` to `b` that lies inside the sphere (centre `c`,
/// radius `w`): the exact solution of |a + s (b − a) − c|² = w² clipped to [0, 1].
#[inline]
pub fn segment_fraction_in_sphere(a: DVec3, b: DVec3, c: DVec3, w: f64) -> f64 {
    let d = b - a;
    let m = a - c;
    let qa = d.length_squared();
    let qc = m.length_squared() - w * w;
    if qa == 0.0 {
        return if qc < 0.0 { 1.0 } else { 0.0 };
    }
    let qb = m.dot(d);
    let disc = qb * qb - qa * qc;
    if disc <= 0.0 {
        return 0.0;
    }
    let sq = disc.sqrt();
    let s1 = (-qb - sq) / qa;
    let s2 = (-qb + sq) / qa;
    (s2.min(1.0) - s1.max(0.0)).max(0.0)
}

/// Volume of the intersection of two spheres (radii `big`, `small`) at centre distance `d`
/// [m³]: zero, the whole smaller sphere, or the lens
/// V = π (R + r − d)² (d² + 2dr − 3r² + 2dR + 6rR − 3R²) / (12 d).
#[inline]
pub fn sphere_sphere_volume(rr: f64, r: f64, d: f64) -> f64 {
    use std::f64::consts::PI;
    if d >= rr + r {
        return 0.0;
    }
    let small = rr.min(r);
    if d <= (rr - r).abs() {
        return 4.0 / 3.0 * PI * small * small * small;
    }
    let h = rr + r - d;
    PI * h * h * (d * d + 2.0 * d * r - 3.0 * r * r + 2.0 * d * rr + 6.0 * r * rr - 3.0 * rr * rr)
        / (12.0 * d)
}

/// One particle as coarse graining sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CgParticle {
    /// Centre, wrapped into the box [m].
    pub x: DVec3,
    pub radius: f64,
    pub mass: f64,
    pub v: DVec3,
    /// Counts in the kinetic stress, ū and T (bed particles; not the intruder, not glued).
    pub kinetic: bool,
}

/// One contact: the branch segment from `a` (wrapped) to `a − r`, force `f` on a.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CgContact {
    pub a: DVec3,
    pub r: DVec3,
    pub f: DVec3,
}

/// The CG fields at a point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CgValue {
    /// Contact part of σ [Pa].
    pub contact: [[f64; 3]; 3],
    /// Kinetic part of σ [Pa].
    pub kinetic: [[f64; 3]; 3],
    /// Granular temperature [J] (0 without particles).
    pub temperature: f64,
    pub phi: f64,
    /// Mass-weighted mean velocity [m/s].
    pub u: DVec3,
    /// Particles with centres inside.
    pub n: usize,
}

impl CgValue {
    /// σ = contact + kinetic [Pa].
    pub fn stress(&self) -> [[f64; 3]; 3] {
        let mut s = self.contact;
        for (i, row) in s.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v += self.kinetic[i][j];
            }
        }
        s
    }
    /// P = tr(σ)/3 [Pa], positive under compression.
    pub fn pressure(&self) -> f64 {
        let s = self.stress();
        (s[0][0] + s[1][1] + s[2][2]) / 3.0
    }
}

/// A snapshot prepared for many CG queries: particles and contacts sorted by height.
#[derive(Debug, Clone, Default)]
pub struct CgFrame {
    pub lx: f64,
    pub lz: f64,
    pub particles: Vec<CgParticle>,
    pub contacts: Vec<CgContact>,
    /// Largest particle radius and branch length, for the height windows [m].
    pub rmax: f64,
    pub lmax: f64,
    /// Optional tags, parallel to `particles`: the particle id ([`NO_ID`] for glued spheres).
    /// Empty when the frame carries no ids (then no particle can be a probe's focus).
    pub particle_id: Vec<u32>,
    /// Optional tags, parallel to `contacts`: the ids of the two particles ([`NO_ID`] for a
    /// glued sphere or a wall). Empty, or as long as `contacts`.
    pub contact_ids: Vec<[u32; 2]>,
}

/// The id tag of a glued sphere or a wall: never a probe's focus.
pub const NO_ID: u32 = u32::MAX;

impl CgFrame {
    /// Sort particles and contacts by height (call after filling them).
    /// The tags, when present, are permuted with their entries; the sorts are stable, so
    /// the order (and every CG sum) is the same with or without tags.
    pub fn prepare(&mut self) {
        if self.particle_id.len() == self.particles.len() && !self.particle_id.is_empty() {
            let mut v: Vec<(CgParticle, u32)> = self
                .particles
                .drain(..)
                .zip(self.particle_id.drain(..))
                .collect();
            v.sort_by(|a, b| a.0.x.y.total_cmp(&b.0.x.y));
            (self.particles, self.particle_id) = v.into_iter().unzip();
        } else {
            self.particle_id.clear();
            self.particles.sort_by(|a, b| a.x.y.total_cmp(&b.x.y));
        }
        if self.contact_ids.len() == self.contacts.len() && !self.contact_ids.is_empty() {
            let mut v: Vec<(CgContact, [u32; 2])> = self
                .contacts
                .drain(..)
                .zip(self.contact_ids.drain(..))
                .collect();
            v.sort_by(|a, b| a.0.a.y.total_cmp(&b.0.a.y));
            (self.contacts, self.contact_ids) = v.into_iter().unzip();
        } else {
            self.contact_ids.clear();
            self.contacts.sort_by(|a, b| a.a.y.total_cmp(&b.a.y));
        }
        self.rmax = self.particles.iter().map(|p| p.radius).fold(0.0, f64::max);
        self.lmax = self
            .contacts
            .iter()
            .map(|c| c.r.length())
            .fold(0.0, f64::max);
    }

    #[inline]
    pub(crate) fn image(&self, p: DVec3, c: DVec3) -> DVec3 {
        let mut d = p - c;
        d.x -= self.lx * (d.x / self.lx).round();
        d.z -= self.lz * (d.z / self.lz).round();
        c + d
    }

    /// Range of sorted entries whose key lies in [lo, hi].
    pub(crate) fn window<T>(
        v: &[T],
        key: impl Fn(&T) -> f64,
        lo: f64,
        hi: f64,
    ) -> std::ops::Range<usize> {
        let a = v.partition_point(|e| key(e) < lo);
        let b = v.partition_point(|e| key(e) <= hi);
        a..b.max(a)
    }

    /// The CG fields at centre `c` with radius `w`.
    pub fn at(&self, c: DVec3, w: f64) -> CgValue {
        let vw = 4.0 / 3.0 * std::f64::consts::PI * w * w * w;
        let mut out = CgValue::default();
        // particles: solid fraction from lens volumes; kinetic quantities from centres inside
        let mut mass = 0.0;
        let mut mom = DVec3::ZERO;
        let pr = Self::window(
            &self.particles,
            |p| p.x.y,
            c.y - w - self.rmax,
            c.y + w + self.rmax,
        );
        let mut vol = 0.0;
        for p in &self.particles[pr.clone()] {
            let x = self.image(p.x, c);
            let d = (x - c).length();
            vol += sphere_sphere_volume(w, p.radius, d);
            if p.kinetic && d < w {
                mass += p.mass;
                mom += p.v * p.mass;
                out.n += 1;
            }
        }
        out.phi = vol / vw;
        if out.n > 0 {
            out.u = mom / mass;
            let mut ek = 0.0;
            for p in &self.particles[pr] {
                if !p.kinetic {
                    continue;
                }
                let x = self.image(p.x, c);
                if (x - c).length() < w {
                    let du = p.v - out.u;
                    ek += p.mass * du.length_squared();
                    let a = [du.x, du.y, du.z];
                    for i in 0..3 {
                        for j in 0..3 {
                            out.kinetic[i][j] += p.mass * a[i] * a[j] / vw;
                        }
                    }
                }
            }
            // 3/2 T = (1/N) Σ ½ m |u'|²
            out.temperature = ek / (3.0 * out.n as f64);
        }
        // contacts: exact fraction of each branch segment inside the sphere
        let cr = Self::window(
            &self.contacts,
            |k| k.a.y,
            c.y - w - self.lmax,
            c.y + w + self.lmax,
        );
        for k in &self.contacts[cr] {
            let a = self.image(k.a, c);
            let frac = segment_fraction_in_sphere(a, a - k.r, c, w);
            if frac > 0.0 {
                let f = [k.f.x, k.f.y, k.f.z];
                let r = [k.r.x, k.r.y, k.r.z];
                for i in 0..3 {
                    for j in 0..3 {
                        out.contact[i][j] += f[i] * r[j] * frac / vw;
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn segment_fraction_closed_forms() {
        let c = DVec3::ZERO;
        // a diameter of the sphere lies fully inside
        assert_eq!(
            segment_fraction_in_sphere(
                DVec3::new(-0.5, 0.0, 0.0),
                DVec3::new(0.5, 0.0, 0.0),
                c,
                1.0
            ),
            1.0
        );
        // a segment from the centre out to 2w: half inside
        let f = segment_fraction_in_sphere(c, DVec3::new(2.0, 0.0, 0.0), c, 1.0);
        assert!((f - 0.5).abs() < 1e-15);
        // a chord at height 0.6 of a unit sphere: half-length 0.8 of a segment of length 4
        let f = segment_fraction_in_sphere(
            DVec3::new(-2.0, 0.6, 0.0),
            DVec3::new(2.0, 0.6, 0.0),
            c,
            1.0,
        );
        assert!((f - 1.6 / 4.0).abs() < 1e-15);
        // a miss
        assert_eq!(
            segment_fraction_in_sphere(
                DVec3::new(-2.0, 1.5, 0.0),
                DVec3::new(2.0, 1.5, 0.0),
                c,
                1.0
            ),
            0.0
        );
    }

    #[test]
    fn lens_volume_limits() {
        let (rr, r) = (1.0, 0.3);
        assert_eq!(sphere_sphere_volume(rr, r, 1.3), 0.0);
        assert!((sphere_sphere_volume(rr, r, 0.2) - 4.0 / 3.0 * PI * 0.027).abs() < 1e-15);
        // continuity at both ends
        let inner = sphere_sphere_volume(rr, r, 0.7 + 1e-12);
        assert!((inner - 4.0 / 3.0 * PI * 0.027).abs() < 1e-9);
        assert!(sphere_sphere_volume(rr, r, 1.3 - 1e-12) < 1e-20);
        // equal spheres at d = R: V = 5/12 π R³
        assert!((sphere_sphere_volume(1.0, 1.0, 1.0) - 5.0 / 12.0 * PI).abs() < 1e-14);
    }
}
