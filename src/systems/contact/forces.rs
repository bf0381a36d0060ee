//! The contact system: evaluates every contact of the lists with the scene's law and adds
//! the forces and torques to the particles.
//!
//! Order of summation (fixed by the lists, independent of the thread count):
//! 1. small–small pairs, block by block (blocks of `Neighbour::block` slots, in parallel):
//!    a block owns the forces of its slots; a pair whose partner lies in another block writes
//!    the partner's share into a buffer slot;
//! 2. the buffered shares, gathered per particle in slot order (in parallel per particle);
//! 3. pairs with glued spheres and large particles, then walls (serial, list order).
//!
//! With `diag` the pass also counts contacts, finds the largest overlap and records every
//! contact's force and branch vector for the coarse-graining probes.

use super::kernel::{PairOut, pair_force};
use super::params::PairParams;
use super::traits::{Law, Tangential};
use crate::scene::resolve::Model;
use crate::state::State;
use crate::systems::broadphase::Lists;
use crate::systems::broadphase::pair_list::J_MASK;
use glam::DVec3;
use rayon::prelude::*;

/// What a recorded contact's partner is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartnerKind {
    Mobile,
    Glued,
    Wall,
}

/// One contact, for coarse graining: the force on `a` and the branch vector r = x_a − x_b
/// (for a wall: from the contact point to the centre of `a`). The branch segment runs from
/// x_a to x_a − r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactRecord {
    pub a: u32,
    pub b: u32,
    pub kind: PartnerKind,
    pub f: DVec3,
    pub r: DVec3,
}

/// Diagnostics of one block (or of the serial pass).
#[derive(Debug, Clone, Default)]
pub struct Diag {
    pub contacts: u64,
    /// Largest δ / min(d_a, d_b).
    pub max_overlap_d: f64,
    /// The pair of the largest overlap: (slot a, partner, kind).
    pub worst: Option<(u32, u32, PartnerKind)>,
    pub records: Vec<ContactRecord>,
}

impl Diag {
    fn reset(&mut self) {
        self.contacts = 0;
        self.max_overlap_d = 0.0;
        self.worst = None;
        self.records.clear();
    }
    #[inline]
    fn note(&mut self, a: u32, b: u32, kind: PartnerKind, ov: f64, f: DVec3, r: DVec3) {
        self.contacts += 1;
        if ov > self.max_overlap_d {
            self.max_overlap_d = ov;
            self.worst = Some((a, b, kind));
        }
        self.records.push(ContactRecord { a, b, kind, f, r });
    }
}

/// Buffers of the contact system (workspace).
#[derive(Debug, Default)]
pub struct ForceWork {
    /// One per block, plus one for the serial pass (last).
    pub diags: Vec<Diag>,
    /// Force exerted by the particles on the glued spheres, last evaluation [N].
    pub glued_reaction: DVec3,
    /// Force exerted by the particles on each wall, last evaluation [N].
    pub wall_reaction: Vec<DVec3>,
    /// Whether the last evaluation filled the diagnostics.
    pub diag_valid: bool,
}

impl ForceWork {
    /// Contacts of the last diagnostic evaluation.
    pub fn contacts(&self) -> u64 {
        self.diags.iter().map(|d| d.contacts).sum()
    }
    /// Largest overlap over the smaller diameter, and where.
    pub fn max_overlap(&self) -> (f64, Option<(u32, u32, PartnerKind)>) {
        let mut best = (0.0, None);
        for d in &self.diags {
            if d.max_overlap_d > best.0 {
                best = (d.max_overlap_d, d.worst);
            }
        }
        best
    }
    /// All contact records of the last diagnostic evaluation, in a fixed order.
    pub fn records(&self) -> impl Iterator<Item = &ContactRecord> {
        self.diags.iter().flat_map(|d| d.records.iter())
    }
}

#[derive(Clone, Copy)]
struct Ptr<T>(*mut T);
unsafe impl<T> Send for Ptr<T> {}
unsafe impl<T> Sync for Ptr<T> {}
impl<T> Ptr<T> {
    /// # Safety
    /// `[a, b)` must be in bounds and not aliased by any other live slice.
    #[inline]
    unsafe fn slice<'a>(self, a: usize, b: usize) -> &'a mut [T] {
        unsafe { std::slice::from_raw_parts_mut(self.0.add(a), b - a) }
    }
}

/// Read-only inputs of the pair loops.
struct Ctx<'a> {
    x: &'a [DVec3],
    v: &'a [DVec3],
    w: &'a [DVec3],
    radius: &'a [f64],
    species: &'a [u8],
    pair: &'a [PairParams],
    ns: usize,
    shifts: &'a [DVec3; 9],
    dt: f64,
    diag: bool,
}

/// Evaluate one small–small block: slots `[i0, i1)`, whose forces are `f`, `t` (offset i0),
/// histories `hist` (offset p0), cross slots `xf`, `xt` (offset c0).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn small_block<L: Law>(
    c: &Ctx,
    start: &[u32],
    nin: &[u32],
    nbr: &[u32],
    cross_start: &[u32],
    i0: usize,
    i1: usize,
    f: &mut [DVec3],
    t: &mut [DVec3],
    hist: &mut [DVec3],
    xf: &mut [DVec3],
    xt: &mut [DVec3],
    diag: &mut Diag,
) {
    let p0 = start[i0] as usize;
    let c0 = cross_start[i0] as usize;
    let mut dummy = DVec3::ZERO;
    let history = <L::T as Tangential>::HISTORY;
    for i in i0..i1 {
        let xi = c.x[i];
        let vi = c.v[i];
        let ri = c.radius[i];
        let rwi = c.w[i] * ri;
        let row = c.species[i] as usize * c.ns;
        let mut fi = DVec3::ZERO;
        let mut ti = DVec3::ZERO;
        let pa = start[i] as usize;
        let pm = pa + nin[i] as usize;
        let pb = start[i + 1] as usize;
        let mut slot = cross_start[i] as usize - c0;
        for p in pa..pb {
            let e = nbr[p];
            let j = (e & J_MASK) as usize;
            let r = xi - c.x[j] - c.shifts[(e >> 28) as usize];
            let rj = c.radius[j];
            let rs = ri + rj;
            let r2 = r.length_squared();
            let h = if history {
                &mut hist[p - p0]
            } else {
                &mut dummy
            };
            if r2 >= rs * rs {
                if history {
                    *h = DVec3::ZERO;
                }
                if p >= pm {
                    xf[slot] = DVec3::ZERO;
                    xt[slot] = DVec3::ZERO;
                    slot += 1;
                }
                continue;
            }
            let dist = r2.sqrt();
            let delta = rs - dist;
            let pp = &c.pair[row + c.species[j] as usize];
            let o: PairOut =
                pair_force::<L>(pp, r, dist, delta, vi - c.v[j], rwi + c.w[j] * rj, h, c.dt);
            fi += o.f;
            ti -= o.c * ri;
            if p < pm {
                f[j - i0] -= o.f;
                t[j - i0] -= o.c * rj;
            } else {
                xf[slot] = o.f;
                xt[slot] = -(o.c * rj);
                slot += 1;
            }
            if c.diag {
                diag.note(
                    i as u32,
                    j as u32,
                    PartnerKind::Mobile,
                    delta / (2.0 * ri.min(rj)),
                    o.f,
                    r,
                );
            }
        }
        f[i - i0] += fi;
        t[i - i0] += ti;
    }
}

/// Evaluate all contacts and add their forces to `st.f`, `st.t` (which hold gravity).
pub fn compute<L: Law>(
    st: &mut State,
    lists: &mut Lists,
    model: &Model,
    work: &mut ForceWork,
    diag: bool,
) {
    let ns_small = st.n_small;
    let block = lists.block;
    let nblocks = ns_small.div_ceil(block);
    if work.diags.len() != nblocks + 1 {
        work.diags.resize_with(nblocks + 1, Diag::default);
    }
    if diag {
        for d in work.diags.iter_mut() {
            d.reset();
        }
    }
    work.diag_valid = diag;
    let State {
        x,
        v,
        w,
        f,
        t,
        radius,
        species,
        glued,
        ..
    } = st;
    let c = Ctx {
        x,
        v,
        w,
        radius,
        species,
        pair: &model.pair,
        ns: model.ns(),
        shifts: &lists.shifts,
        dt: model.dt,
        diag,
    };
    let ss = &mut lists.ss;
    let (start, nin, nbr, cross_start) = (&ss.start, &ss.nin, &ss.nbr, &ss.cross_start);
    let fp = Ptr(f.as_mut_ptr());
    let tp = Ptr(t.as_mut_ptr());
    let hp = Ptr(ss.hist.as_mut_ptr());
    let xfp = Ptr(ss.cross_f.as_mut_ptr());
    let xtp = Ptr(ss.cross_t.as_mut_ptr());
    let history = <L::T as Tangential>::HISTORY;
    let run_block = |b: usize, d: &mut Diag| {
        let i0 = b * block;
        let i1 = ((b + 1) * block).min(ns_small);
        let (p0, p1) = (start[i0] as usize, start[i1] as usize);
        let (c0, c1) = (cross_start[i0] as usize, cross_start[i1] as usize);
        // SAFETY: blocks own disjoint slot ranges [i0, i1), pair ranges [p0, p1) and cross
        // ranges [c0, c1) (rows are contiguous and ordered by slot).
        unsafe {
            let hist = if history {
                hp.slice(p0, p1)
            } else {
                hp.slice(0, 0)
            };
            small_block::<L>(
                &c,
                start,
                nin,
                nbr,
                cross_start,
                i0,
                i1,
                fp.slice(i0, i1),
                tp.slice(i0, i1),
                hist,
                xfp.slice(c0, c1),
                xtp.slice(c0, c1),
                d,
            );
        }
    };
    let (block_diags, _) = work.diags.split_at_mut(nblocks);
    if rayon::current_num_threads() > 1 && nblocks > 1 {
        block_diags
            .par_iter_mut()
            .enumerate()
            .for_each(|(b, d)| run_block(b, d));
    } else {
        for (b, d) in block_diags.iter_mut().enumerate() {
            run_block(b, d);
        }
    }
    // gather the cross shares, per particle in slot order
    let (gs, gslot, xf, xt) = (&ss.gather_start, &ss.gather_slot, &ss.cross_f, &ss.cross_t);
    if !xf.is_empty() {
        let gather = |(j, (fj, tj)): (usize, (&mut DVec3, &mut DVec3))| {
            for k in gs[j] as usize..gs[j + 1] as usize {
                let s = gslot[k] as usize;
                *fj -= xf[s];
                *tj += xt[s];
            }
        };
        if rayon::current_num_threads() > 1 {
            f[..ns_small]
                .par_iter_mut()
                .zip(t[..ns_small].par_iter_mut())
                .enumerate()
                .with_min_len(1024)
                .for_each(gather);
        } else {
            f[..ns_small]
                .iter_mut()
                .zip(t[..ns_small].iter_mut())
                .enumerate()
                .for_each(gather);
        }
    }
    // serial pass: glued spheres, large particles, walls
    let d = &mut work.diags[nblocks];
    let mut dummy = DVec3::ZERO;
    let mut glued_reaction = DVec3::ZERO;
    for (k, e) in lists.extra.iter().enumerate() {
        let (a, b) = (e.a as usize, e.b as usize);
        let (xb, vb, wb, rb) = if e.glued {
            (glued.x[b], DVec3::ZERO, DVec3::ZERO, glued.radius[b])
        } else {
            (x[b], v[b], w[b], radius[b])
        };
        let r = x[a] - xb - lists.shifts[e.code as usize];
        let ra = radius[a];
        let rs = ra + rb;
        let r2 = r.length_squared();
        let h = if history {
            &mut lists.extra_hist[k]
        } else {
            &mut dummy
        };
        if r2 >= rs * rs {
            if history {
                *h = DVec3::ZERO;
            }
            continue;
        }
        let dist = r2.sqrt();
        let delta = rs - dist;
        let pp = if e.glued {
            &model.pair_glued[e.pp as usize]
        } else {
            &model.pair[e.pp as usize]
        };
        let o = pair_force::<L>(
            pp,
            r,
            dist,
            delta,
            v[a] - vb,
            w[a] * ra + wb * rb,
            h,
            model.dt,
        );
        f[a] += o.f;
        t[a] -= o.c * ra;
        if e.glued {
            glued_reaction -= o.f;
        } else {
            f[b] -= o.f;
            t[b] -= o.c * rb;
        }
        if diag {
            let kind = if e.glued {
                PartnerKind::Glued
            } else {
                PartnerKind::Mobile
            };
            d.note(e.a, e.b, kind, delta / (2.0 * ra.min(rb)), o.f, r);
        }
    }
    work.glued_reaction = glued_reaction;
    work.wall_reaction.clear();
    work.wall_reaction.resize(model.walls.len(), DVec3::ZERO);
    for (k, wp) in lists.walls.iter().enumerate() {
        let a = wp.a as usize;
        let wall = model.walls[wp.wall as usize];
        let hgt = x[a].y - wall.y;
        let dist = if wall.up { hgt } else { -hgt };
        let ra = radius[a];
        let h = if history {
            &mut lists.wall_hist[k]
        } else {
            &mut dummy
        };
        if dist >= ra || dist <= 0.0 {
            if history {
                *h = DVec3::ZERO;
            }
            continue;
        }
        let r = DVec3::new(0.0, hgt, 0.0);
        let pp = &model.wall_params[species[a] as usize];
        let o = pair_force::<L>(pp, r, dist, ra - dist, v[a], w[a] * ra, h, model.dt);
        f[a] += o.f;
        t[a] -= o.c * ra;
        work.wall_reaction[wp.wall as usize] -= o.f;
        if diag {
            d.note(
                wp.a,
                wp.wall,
                PartnerKind::Wall,
                (ra - dist) / (2.0 * ra),
                o.f,
                r,
            );
        }
    }
}
