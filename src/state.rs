//! The simulation state: what a checkpoint holds. Dense per-particle arrays in storage order
//! (the broadphase permutes them along the cell order at every list rebuild), the glued
//! spheres, and the step counter. The contact histories are state too; they live aligned
//! with the neighbour lists for speed and are exported by id (see
//! [`crate::systems::broadphase::Lists::export_history`]).
//!
//! Built from the World and written back to it whenever an output reads the World
//! ([`crate::world::sync`]).

use crate::scene::resolve::Model;
use glam::DVec3;

/// Glued spheres: static, never integrated.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GluedSet {
    pub id: Vec<u32>,
    pub species: Vec<u8>,
    pub radius: Vec<f64>,
    pub x: Vec<DVec3>,
}

impl GluedSet {
    pub fn len(&self) -> usize {
        self.id.len()
    }
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }
}

/// Centre, velocity and angular velocity of one mobile particle, stored together (72 B):
/// the contact pass reads all three of each partner, from two cache lines instead of the
/// three of separate arrays. Against three arrays (README, *Performance*, "x, v, ω in one
/// record"): 1M particles 1.07–1.09 × the throughput on one thread, 1.06 on two; 256k 1.02;
/// chute25 (16k) level. Bit-identical: the same arithmetic in the same order.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Kin {
    pub x: DVec3,
    pub v: DVec3,
    pub w: DVec3,
}

/// The x, v, ω records read through a raw pointer: the contact pass reads them so while,
/// where the contact pass also ends the step ([`crate::systems::contact_pass::fused_end`]), a block's
/// thread updates its *far* particles in place, records no other block reads. No reference
/// then ever covers a record another thread writes.
#[derive(Debug, Clone, Copy)]
pub struct KinView<'a> {
    ptr: *const Kin,
    len: usize,
    _life: std::marker::PhantomData<&'a [Kin]>,
}

// SAFETY: a read-only view; who may read which record while another thread writes is the
// contract of `from_raw`.
unsafe impl Send for KinView<'_> {}
unsafe impl Sync for KinView<'_> {}

impl<'a> KinView<'a> {
    /// # Safety
    /// `ptr` must point to `len` records that outlive `'a`, and no record may be written
    /// while it is read through the view (records read through it may be written by others
    /// only at times it is not read, with the passes' synchronisation in between).
    pub unsafe fn from_raw(ptr: *const Kin, len: usize) -> KinView<'a> {
        KinView {
            ptr,
            len,
            _life: std::marker::PhantomData,
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn as_ptr(&self) -> *const Kin {
        self.ptr
    }

    /// Record `i`, bounds-checked.
    #[inline(always)]
    pub fn at(&self, i: usize) -> &'a Kin {
        assert!(i < self.len, "record {i} of {}", self.len);
        // SAFETY: in bounds; see `from_raw` for concurrent writes.
        unsafe { &*self.ptr.add(i) }
    }

    /// # Safety
    /// `i < len`.
    #[inline(always)]
    pub unsafe fn get_unchecked(&self, i: usize) -> &'a Kin {
        // SAFETY: the caller's bound; see `from_raw` for concurrent writes.
        unsafe { &*self.ptr.add(i) }
    }
}

/// What has a centre: a bare position or a particle's [`Kin`].
pub trait Centre {
    fn centre(&self) -> DVec3;
}

impl Centre for DVec3 {
    #[inline]
    fn centre(&self) -> DVec3 {
        *self
    }
}

impl Centre for Kin {
    #[inline]
    fn centre(&self) -> DVec3 {
        self.x
    }
}

/// Dense state of the mobile particles.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct State {
    /// Steps done; simulated time is `step × dt`.
    pub step: u64,
    /// Stable ids, storage order.
    pub id: Vec<u32>,
    pub species: Vec<u8>,
    pub radius: Vec<f64>,
    /// Centre [m] (continuous between list rebuilds, wrapped into the box at rebuilds),
    /// velocity [m/s] and angular velocity [rad/s] of each particle, in one record.
    pub kin: Vec<Kin>,
    /// Force and torque of the last evaluation (needed by the next velocity-Verlet kick).
    pub f: Vec<DVec3>,
    pub t: Vec<DVec3>,
    /// Centres at the last list build: the list is a function of these, so a checkpoint that
    /// stores them restarts bit-identically at any step.
    pub x_ref: Vec<DVec3>,
    /// Slots [0, n_small) are in the cell list; [n_small, n) are large (the intruder).
    pub n_small: usize,
    pub glued: GluedSet,
    /// Storage slot of each mobile id.
    pub slot_of_id: Vec<u32>,
    /// Periodic image counts (ix, iy, iz) of each particle, storage order: how many box
    /// lengths the wraps at list rebuilds have taken off its x and z (iy is always 0: y is not
    /// periodic). The unwrapped centre is x + (ix l_x, 0, iz l_z) after
    /// [`State::image_of`]. Observed only (the dumps' image flags); no result depends on it.
    /// Empty or short (a state built before it existed) reads as zeros.
    pub image: Vec<[i32; 3]>,
}

impl State {
    pub fn n(&self) -> usize {
        self.kin.len()
    }

    /// Whether a mobile species is "large": cut out of the cell list and paired with the bed
    /// through the cells it covers, so that cells stay sized for the bed.
    pub fn is_large(model: &Model, species: usize) -> bool {
        model.species[species].diameter > model.d_ref * (1.0 + 1e-9)
    }

    /// Make `image` one entry per particle (new particles, e.g. an inserted intruder, and a
    /// state without image counts start at zero).
    pub fn ensure_image(&mut self) {
        self.image.resize(self.n(), [0; 3]);
    }

    /// Wrap every centre into the box (x and z into [0, l)), adding the box lengths taken
    /// off to the image counts.
    pub fn wrap_centres(&mut self, lx: f64, lz: f64) {
        use crate::team;
        self.ensure_image();
        for (k, im) in self.kin.iter().zip(self.image.iter_mut()) {
            let d = shift_of(k.x, lx, lz);
            im[0] += d[0];
            im[2] += d[2];
        }
        team::for_each_mut(team::worth(self.n_small), &mut self.kin, |_, k| {
            k.x = wrap_point(k.x, lx, lz)
        });
    }

    /// Image counts of slot `s` for its centre wrapped into the box: the counts of the
    /// rebuilds' wraps plus the box lengths its current (continuous) centre lies outside.
    pub fn image_of(&self, s: usize, lx: f64, lz: f64) -> [i32; 3] {
        let base = self.image.get(s).copied().unwrap_or([0; 3]);
        let d = shift_of(self.kin[s].x, lx, lz);
        [base[0] + d[0], 0, base[2] + d[2]]
    }

    /// Recompute `slot_of_id` after a permutation.
    pub fn update_slots(&mut self) {
        let max = self
            .id
            .iter()
            .copied()
            .max()
            .map(|m| m as usize + 1)
            .unwrap_or(0);
        self.slot_of_id.clear();
        self.slot_of_id.resize(max, u32::MAX);
        for (s, &id) in self.id.iter().enumerate() {
            self.slot_of_id[id as usize] = s as u32;
        }
    }

    /// Apply a permutation to the small particles: new slot `k` takes old slot `perm[k]`.
    /// `scratch` is reused between calls.
    ///
    /// Each array is gathered into the scratch buffer (the small particles on the step's
    /// thread team when there are many, the large ones copied), which then takes the array's
    /// place: the old array becomes the next one's scratch, so nothing is copied back.
    pub fn permute_small(&mut self, perm: &[u32], scratch: &mut PermuteScratch) {
        debug_assert_eq!(perm.len(), self.n_small);
        fn apply<T: Copy + Send + Sync>(v: &mut Vec<T>, perm: &[u32], tmp: &mut Vec<T>) {
            use crate::team;
            let (ns, n) = (perm.len(), v.len());
            assert!(ns <= n);
            tmp.clear();
            tmp.reserve(n);
            let spare = &mut tmp.spare_capacity_mut()[..n];
            for (d, s) in spare[ns..].iter_mut().zip(&v[ns..]) {
                d.write(*s);
            }
            let src = &v[..];
            team::for_each_mut(team::worth(ns), &mut spare[..ns], |k, d| {
                d.write(src[perm[k] as usize]);
            });
            // SAFETY: places [0, ns) were written by the gather, [ns, n) by the copy above.
            unsafe { tmp.set_len(n) };
            std::mem::swap(v, tmp);
        }
        apply(&mut self.kin, perm, &mut scratch.kin);
        apply(&mut self.f, perm, &mut scratch.v3);
        apply(&mut self.t, perm, &mut scratch.v3);
        apply(&mut self.radius, perm, &mut scratch.f);
        apply(&mut self.id, perm, &mut scratch.u32s);
        apply(&mut self.species, perm, &mut scratch.u8s);
        self.ensure_image();
        apply(&mut self.image, perm, &mut scratch.images);
        self.update_slots();
    }

    /// Total kinetic energy (translation and rotation) [J], summed in id order so that it
    /// does not depend on the storage order.
    pub fn kinetic_energy(&self, model: &Model) -> f64 {
        let mut e = 0.0;
        for &s in &self.slot_of_id {
            if s == u32::MAX {
                continue;
            }
            let s = s as usize;
            let sp = &model.species[self.species[s] as usize];
            e += 0.5 * sp.mass * self.kin[s].v.length_squared()
                + 0.5 / sp.inv_inertia * self.kin[s].w.length_squared();
        }
        e
    }
}

/// Reusable buffers for [`State::permute_small`].
#[derive(Debug, Default)]
pub struct PermuteScratch {
    pub kin: Vec<Kin>,
    pub v3: Vec<DVec3>,
    pub f: Vec<f64>,
    pub u32s: Vec<u32>,
    pub u8s: Vec<u8>,
    pub images: Vec<[i32; 3]>,
}

/// Box lengths (x, ·, z) that wrapping `p` into the box takes off: p = wrap(p) + (d_x l_x, 0,
/// d_z l_z). Rounded, so exact whatever the rounding of the wrap.
#[inline]
pub fn shift_of(p: DVec3, lx: f64, lz: f64) -> [i32; 3] {
    let w = wrap_point(p, lx, lz);
    [
        ((p.x - w.x) / lx).round() as i32,
        0,
        ((p.z - w.z) / lz).round() as i32,
    ]
}

/// Wrap x and z into [0, l).
#[inline]
pub fn wrap_coord(x: f64, l: f64) -> f64 {
    let mut y = x - l * (x / l).floor();
    if y >= l {
        y -= l;
    }
    if y < 0.0 {
        y = 0.0;
    }
    y
}

/// Wrap a point's x and z into the box.
#[inline]
pub fn wrap_point(p: DVec3, lx: f64, lz: f64) -> DVec3 {
    DVec3::new(wrap_coord(p.x, lx), p.y, wrap_coord(p.z, lz))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wrapping counts the box lengths taken off; the unwrapped centre x + (ix l_x, 0, iz l_z)
    /// is the continuous one, before and after the wrap, in either direction.
    #[test]
    fn wrapping_counts_images_and_the_unwrapped_centre_is_continuous() {
        let (lx, lz) = (0.05, 0.02);
        let x = DVec3::new(2.3 * lx, 0.7, -0.4 * lz);
        let mut st = State {
            kin: vec![Kin {
                x,
                ..Kin::default()
            }],
            n_small: 1,
            ..State::default()
        };
        let unwrapped = |st: &State| {
            let w = wrap_point(st.kin[0].x, lx, lz);
            let i = st.image_of(0, lx, lz);
            w + DVec3::new(i[0] as f64 * lx, 0.0, i[2] as f64 * lz)
        };
        assert_eq!(st.image_of(0, lx, lz), [2, 0, -1]);
        let before = unwrapped(&st);
        st.wrap_centres(lx, lz);
        assert_eq!(st.image, vec![[2, 0, -1]]);
        assert!(st.kin[0].x.x < lx && st.kin[0].x.z >= 0.0);
        assert!((unwrapped(&st) - x).length() < 1e-15 && (before - x).length() < 1e-15);
        // moving on past the lower x boundary: the counts go down again
        st.kin[0].x.x -= 0.9 * lx;
        st.kin[0].x.x -= 0.2 * lx;
        assert_eq!(st.image_of(0, lx, lz)[0], 1);
        st.wrap_centres(lx, lz);
        assert_eq!(st.image[0][0], 1);
    }

    /// The permutation moves every array's small particles alike and keeps the large ones,
    /// on one thread and on the team (enough particles for the parallel gather), twice in a
    /// row (the second reuses the swapped-in scratch buffers).
    #[test]
    fn permute_small_moves_every_array_alike_on_any_thread_count() {
        let (ns, nl) = (crate::team::PARALLEL_MIN + 1000, 2);
        let n = ns + nl;
        let vec3 = |k: usize, s: f64| DVec3::new(k as f64 * s, 1.0 + k as f64, -(k as f64));
        let mut st = State {
            id: (0..n as u32).collect(),
            species: (0..n).map(|k| (k % 3) as u8).collect(),
            radius: (0..n).map(|k| k as f64 * 1e-3).collect(),
            kin: (0..n)
                .map(|k| Kin {
                    x: vec3(k, 1.0),
                    v: vec3(k, 2.0),
                    w: vec3(k, 3.0),
                })
                .collect(),
            f: (0..n).map(|k| vec3(k, 4.0)).collect(),
            t: (0..n).map(|k| vec3(k, 5.0)).collect(),
            image: (0..n).map(|k| [k as i32, 0, -(k as i32)]).collect(),
            n_small: ns,
            ..State::default()
        };
        st.x_ref = st.kin.iter().map(|k| k.x).collect();
        // new slot k takes old slot (11 k + 3) mod ns (11 and ns are coprime)
        assert_ne!(ns % 11, 0);
        let perm: Vec<u32> = (0..ns).map(|k| ((11 * k + 3) % ns) as u32).collect();
        let mut want = st.clone();
        for _ in 0..2 {
            let old = want.clone();
            for k in 0..ns {
                let p = perm[k] as usize;
                want.id[k] = old.id[p];
                want.species[k] = old.species[p];
                want.radius[k] = old.radius[p];
                want.kin[k] = old.kin[p];
                want.f[k] = old.f[p];
                want.t[k] = old.t[p];
                want.image[k] = old.image[p];
            }
        }
        want.update_slots();
        for threads in 1..=2 {
            let pool = crate::team::pool(threads);
            let got = pool.install(|| {
                let mut s = st.clone();
                let mut scratch = PermuteScratch::default();
                s.permute_small(&perm, &mut scratch);
                s.permute_small(&perm, &mut scratch);
                s
            });
            assert_eq!(got, want, "{threads} threads");
        }
    }
}
