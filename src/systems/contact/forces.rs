//! The contact system: evaluates every contact of the lists with the scene's law and adds
//! the forces and torques to the particles.
//!
//! Order of summation (fixed by the lists, independent of the thread count):
//! 1. small–small pairs, block by block (the force blocks of the list, `Neighbour::block`
//!    slots on average, in parallel): a block owns the forces of its slots; a touching pair
//!    whose partner lies in another block records the partner's share ([`CrossShare`]) in
//!    the block's buffer, in list order;
//! 2. each block's pairs of its particles with glued spheres, in its task right after its
//!    sphere pairs (by particle, then glued sphere), then those with walls (by particle,
//!    then wall) of its particles that have no pair with a large sphere;
//! 3. pairs of large particles, then the remaining walls (serial, list order): a particle
//!    with a large-sphere pair gets its walls after that pair, as every particle did when
//!    all walls were serial, so the order per particle is the same for all;
//! 4. (after the tether) the recorded shares, block by block in list order, each added by
//!    the thread that owns its particle in [`crate::systems::integrate::finish`].
//!
//! With `diag` the pass also counts contacts, finds the largest overlap and records every
//! contact's force and branch vector for the coarse-graining probes.

use super::kernel::{PairOut, pair_force};
use super::params::PairParams;
use super::prefetch;
use super::traits::{Law, Tangential};
use crate::scene::resolve::Model;
use crate::scene::resolve::WallSpec;
use crate::state::{KinView, State};
use crate::systems::broadphase::Lists;
use crate::systems::broadphase::large::{ExtraPair, WallPair, wall_distance};
use crate::systems::broadphase::pair_list::{CrossShare, J_MASK};
use crate::systems::fused_end::{BlockArrays, FusedEnd};
use crate::systems::team::{self, Padded, SharedMut};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use glam::DVec3;

/// Counts its block as done when dropped (also on unwinding).
struct Arrive<'a>(&'a AtomicUsize);
impl Drop for Arrive<'_> {
    fn drop(&mut self) {
        self.0.fetch_add(1, Ordering::Release);
    }
}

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

/// Diagnostics of one block (or of the serial pass), alone on its cache lines: the blocks'
/// `Diag`s lie side by side and are written by different threads.
#[derive(Debug, Clone, Default)]
#[repr(align(128))]
pub struct Diag {
    pub contacts: u64,
    /// Largest δ / min(d_a, d_b).
    pub max_overlap_d: f64,
    /// The pair of the largest overlap: (slot a, partner, kind).
    pub worst: Option<(u32, u32, PartnerKind)>,
    pub records: Vec<ContactRecord>,
    /// Force of the block's particles on the glued spheres, every evaluation (not only
    /// diagnostic ones) [N].
    pub glued_reaction: DVec3,
    /// Force of the block's particles on each wall, every evaluation [N].
    pub wall_reaction: Vec<DVec3>,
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
    /// Per block of the last pass with the end of step ([`crate::systems::fused_end`]):
    /// seconds of its contacts, and of its wait for the other blocks' contacts.
    pub fused_split: Vec<Padded<(f64, f64)>>,
    /// Blocks whose contacts are done, in a pass with the end of step.
    blocks_done: AtomicUsize,
    /// Passes that did the end of step too, so far.
    pub fused_passes: u64,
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

/// Read-only inputs of the pair loops.
struct Ctx<'a> {
    /// x, v, ω of each particle.
    kin: KinView<'a>,
    /// Radius by species [m]: the pair loops read a particle's radius from its species
    /// (one byte per particle, 1 MB at a million particles) rather than from the 8 B per
    /// particle radius array, whose partner reads miss the cache once the scene outgrows it.
    sp_radius: &'a [f64],
    glued_x: &'a [DVec3],
    glued_radius: &'a [f64],
    pair_glued: &'a [PairParams],
    walls: &'a [WallSpec],
    /// Particle–wall parameters by the particle's species.
    wall_params: &'a [PairParams],
    species: &'a [u8],
    pair: &'a [PairParams],
    ns: usize,
    shifts: &'a [DVec3; 9],
    dt: f64,
    diag: bool,
    /// Prefetch the partners' data ahead of the scan ([`Lists::prefetch_on`]).
    prefetch: bool,
}

impl Ctx<'_> {
    /// Radius of small particle `a` [m], from its species.
    ///
    /// # Safety
    /// `a` must be a slot of the small particles.
    #[inline(always)]
    unsafe fn radius_of(&self, a: usize) -> f64 {
        unsafe {
            *self
                .sp_radius
                .get_unchecked(*self.species.get_unchecked(a) as usize)
        }
    }
}

/// Contacts per batch: the kernel runs over 8 lanes at a time (one AVX-512 register of f64).
const LANES: usize = 16;

/// One batch of contacts in structure-of-arrays form.
#[derive(Clone, Copy)]
struct Batch {
    n: usize,
    i: [u32; LANES],
    j: [u32; LANES],
    p: [u32; LANES],
    /// Whether the partner lies in another block.
    cross: [bool; LANES],
    rx: [f64; LANES],
    ry: [f64; LANES],
    rz: [f64; LANES],
    r2: [f64; LANES],
    rs: [f64; LANES],
    dvx: [f64; LANES],
    dvy: [f64; LANES],
    dvz: [f64; LANES],
    rwx: [f64; LANES],
    rwy: [f64; LANES],
    rwz: [f64; LANES],
    hx: [f64; LANES],
    hy: [f64; LANES],
    hz: [f64; LANES],
    /// Pair-type index into `Ctx::pair`.
    pt: [u32; LANES],
    fx: [f64; LANES],
    fy: [f64; LANES],
    fz: [f64; LANES],
    cx: [f64; LANES],
    cy: [f64; LANES],
    cz: [f64; LANES],
}

impl Batch {
    fn new() -> Self {
        let z = [0.0; LANES];
        Batch {
            n: 0,
            i: [0; LANES],
            j: [0; LANES],
            p: [0; LANES],
            cross: [false; LANES],
            rx: [1.0; LANES],
            ry: z,
            rz: z,
            r2: [1.0; LANES],
            rs: [2.0; LANES],
            dvx: z,
            dvy: z,
            dvz: z,
            rwx: z,
            rwy: z,
            rwz: z,
            hx: z,
            hy: z,
            hz: z,
            pt: [0; LANES],
            fx: z,
            fy: z,
            fz: z,
            cx: z,
            cy: z,
            cz: z,
        }
    }
}

/// The kernel over all lanes of a batch (unused lanes hold harmless padding). Inlined into
/// the per-ISA block functions, where the lane loop vectorises.
#[inline(always)]
fn kernel_lanes<L: Law, const UNIFORM: bool>(b: &mut Batch, pair: &[PairParams], dt: f64) {
    let p0 = pair[b.pt[0] as usize];
    for l in 0..LANES {
        let pp = if UNIFORM { p0 } else { pair[b.pt[l] as usize] };
        let r = DVec3::new(b.rx[l], b.ry[l], b.rz[l]);
        let dist = b.r2[l].sqrt();
        let delta = b.rs[l] - dist;
        let mut h = DVec3::new(b.hx[l], b.hy[l], b.hz[l]);
        let o = pair_force::<L>(
            &pp,
            r,
            dist,
            delta,
            DVec3::new(b.dvx[l], b.dvy[l], b.dvz[l]),
            DVec3::new(b.rwx[l], b.rwy[l], b.rwz[l]),
            &mut h,
            dt,
        );
        b.fx[l] = o.f.x;
        b.fy[l] = o.f.y;
        b.fz[l] = o.f.z;
        b.cx[l] = o.c.x;
        b.cy[l] = o.c.y;
        b.cz[l] = o.c.z;
        b.hx[l] = h.x;
        b.hy[l] = h.y;
        b.hz[l] = h.z;
    }
}

/// Mutable outputs of one block.
struct BlockOut<'a> {
    i0: usize,
    p0: usize,
    f: &'a mut [DVec3],
    t: &'a mut [DVec3],
    hist: &'a mut [DVec3],
    shares: &'a mut Vec<CrossShare>,
    /// The block's pairs with glued spheres (by particle) and their histories.
    glued: &'a [ExtraPair],
    glued_hist: &'a mut [DVec3],
    /// The block's wall pairs (by particle) and their histories.
    walls: &'a [WallPair],
    wall_hist: &'a mut [DVec3],
    diag: &'a mut Diag,
}

/// Compute a batch and add its forces in contact order (the order of the list, whatever
/// the batching, so the sums do not depend on it).
///
/// The scan only records the list entry `p` and row `i` of each contact; the pair's geometry
/// is recomputed here, for contacts only.
#[inline(always)]
fn flush<L: Law>(b: &mut Batch, c: &Ctx, ss: &SsRefs, o: &mut BlockOut) {
    let history = <L::T as Tangential>::HISTORY;
    for l in 0..b.n {
        let (i, p) = (b.i[l] as usize, b.p[l] as usize);
        // SAFETY: p is an entry of row i of this block's list and j one of its partners,
        // both checked when the list was built.
        unsafe {
            let e = *ss.nbr.get_unchecked(p);
            let j = (e & J_MASK) as usize;
            debug_assert!(j < c.kin.len() && i < c.kin.len());
            let (ki, kj) = (c.kin.get_unchecked(i), c.kin.get_unchecked(j));
            let r = ki.x - kj.x - *c.shifts.get_unchecked((e >> 28) as usize);
            let (ri, rj) = (c.radius_of(i), c.radius_of(j));
            let pm = *ss.start.get_unchecked(i) as usize + *ss.nin.get_unchecked(i) as usize;
            b.j[l] = j as u32;
            b.cross[l] = p >= pm;
            b.rx[l] = r.x;
            b.ry[l] = r.y;
            b.rz[l] = r.z;
            b.r2[l] = r.length_squared();
            b.rs[l] = ri + rj;
            let dv = ki.v - kj.v;
            let rw = ki.w * ri + kj.w * rj;
            b.dvx[l] = dv.x;
            b.dvy[l] = dv.y;
            b.dvz[l] = dv.z;
            b.rwx[l] = rw.x;
            b.rwy[l] = rw.y;
            b.rwz[l] = rw.z;
            if history {
                let h = *o.hist.get_unchecked(p - o.p0);
                b.hx[l] = h.x;
                b.hy[l] = h.y;
                b.hz[l] = h.z;
            }
            b.pt[l] = (*c.species.get_unchecked(i) as usize * c.ns
                + *c.species.get_unchecked(j) as usize) as u32;
        }
    }
    for l in b.n..LANES {
        b.pt[l] = b.pt[0];
    }
    if b.pt.iter().all(|&t| t == b.pt[0]) {
        kernel_lanes::<L, true>(b, c.pair, c.dt);
    } else {
        kernel_lanes::<L, false>(b, c.pair, c.dt);
    }
    // runs of the same i are summed in registers and added once
    let mut cur = b.i[0] as usize;
    let mut fi = DVec3::ZERO;
    let mut ti = DVec3::ZERO;
    for l in 0..b.n {
        let (i, j) = (b.i[l] as usize, b.j[l] as usize);
        let fo = DVec3::new(b.fx[l], b.fy[l], b.fz[l]);
        let co = DVec3::new(b.cx[l], b.cy[l], b.cz[l]);
        // SAFETY: i is in this block, j too for an in-block pair; p is this block's entry.
        unsafe {
            if i != cur {
                *o.f.get_unchecked_mut(cur - o.i0) += fi;
                *o.t.get_unchecked_mut(cur - o.i0) += ti;
                fi = DVec3::ZERO;
                ti = DVec3::ZERO;
                cur = i;
            }
            let (ri, rj) = (c.radius_of(i), c.radius_of(j));
            fi += fo;
            ti -= co * ri;
            if !b.cross[l] {
                debug_assert!(j >= o.i0 && j - o.i0 < o.f.len());
                *o.f.get_unchecked_mut(j - o.i0) -= fo;
                *o.t.get_unchecked_mut(j - o.i0) -= co * rj;
            } else {
                // within the capacity reserved at the build (one per cross entry)
                debug_assert!(o.shares.len() < o.shares.capacity());
                o.shares.push(CrossShare {
                    j: j as u32,
                    f: fo,
                    t: -(co * rj),
                });
            }
            if history {
                *o.hist.get_unchecked_mut(b.p[l] as usize - o.p0) =
                    DVec3::new(b.hx[l], b.hy[l], b.hz[l]);
            }
            if c.diag {
                let r = DVec3::new(b.rx[l], b.ry[l], b.rz[l]);
                let delta = b.rs[l] - b.r2[l].sqrt();
                o.diag.note(
                    i as u32,
                    j as u32,
                    PartnerKind::Mobile,
                    delta / (2.0 * ri.min(rj)),
                    fo,
                    r,
                );
            }
        }
    }
    if b.n > 0 {
        o.f[cur - o.i0] += fi;
        o.t[cur - o.i0] += ti;
    }
    b.n = 0;
}

/// Evaluate one small–small block: slots `[i0, i1)`.
///
/// The scan is branch-free: every entry's index is written into the next free lane, which
/// only advances for a contact, and an open pair's history is masked to zero (a contact's is
/// read and rewritten by the flush, which comes later).
#[inline(always)]
fn small_block_impl<L: Law>(c: &Ctx, ss: &SsRefs, i0: usize, i1: usize, o: &mut BlockOut) {
    let history = <L::T as Tangential>::HISTORY;
    let mut b = Batch::new();
    o.shares.clear();
    assert!(
        ss.start[i1] as usize <= ss.nbr.len()
            && i1 <= c.kin.len()
            && o.hist.len()
                >= if history {
                    ss.start[i1] as usize - o.p0
                } else {
                    0
                }
    );
    let (pa, pb) = (ss.start[i0] as usize, ss.start[i1] as usize);
    assert!(ss.owner.len() >= pb);
    for p in pa..pb {
        // SAFETY: p < start[i1] ≤ nbr.len() = owner.len() (asserted above); i = owner[p] is
        // in [i0, i1) and j and the image code were checked when the list was built; hist
        // covers this block's entries.
        let touching = unsafe {
            if c.prefetch {
                let q = (p + prefetch::DISTANCE).min(pb - 1);
                let jq = (*ss.nbr.get_unchecked(q) & J_MASK) as usize;
                prefetch::partner(c.kin.as_ptr(), o.f, o.t, jq, jq.wrapping_sub(o.i0));
                prefetch::entries(ss.owner, ss.nbr, q + prefetch::LIST_AHEAD);
                if history {
                    prefetch::history(o.hist, q - o.p0);
                }
            }
            let i = *ss.owner.get_unchecked(p) as usize;
            debug_assert!(i >= i0 && i < i1);
            let xi = c.kin.get_unchecked(i).x;
            let ri = c.radius_of(i);
            let e = *ss.nbr.get_unchecked(p);
            let j = (e & J_MASK) as usize;
            debug_assert!(j < c.kin.len());
            let r = xi - c.kin.get_unchecked(j).x - *c.shifts.get_unchecked((e >> 28) as usize);
            let rs = ri + c.radius_of(j);
            let touching = r.length_squared() < rs * rs;
            if history {
                let h = o.hist.get_unchecked_mut(p - o.p0);
                // opaque: a mask LLVM can see is 0 or all ones turns this store into a
                // masked store (`vmaskmovpd` on AVX2), microcoded and slow on AMD Zen
                let keep = opaque_mask((touching as u64).wrapping_neg());
                *h = DVec3::new(
                    f64::from_bits(h.x.to_bits() & keep),
                    f64::from_bits(h.y.to_bits() & keep),
                    f64::from_bits(h.z.to_bits() & keep),
                );
            }
            *b.p.get_unchecked_mut(b.n) = p as u32;
            *b.i.get_unchecked_mut(b.n) = i as u32;
            touching
        };
        b.n += touching as usize;
        if b.n == LANES {
            flush::<L>(&mut b, c, ss, o);
        }
    }
    if b.n > 0 {
        flush::<L>(&mut b, c, ss, o);
    }
}

/// `m` unchanged, but hidden from the optimiser (an empty `asm!` block, no instruction).
///
/// The scan masks each open pair's history with `ξ & m` (m = 0 or all ones) and stores it
/// back. Knowing m is one of the two, LLVM rewrites that into a store of ξ's x, y under a mask
/// (`vmaskmovpd` in the AVX2 build): a microcoded instruction on AMD Zen that took 25 % of
/// the contact pass on a Zen 3 machine (2026-12-21, chute25 on one thread: 7.6 × 10⁶
/// particle-steps/s with it, 8.1 × 10⁶ with no SIMD at all, 11.6 × 10⁶ without it). With m
/// opaque the store is a plain one; the stored bits are the same.
#[inline(always)]
fn opaque_mask(m: u64) -> u64 {
    #[allow(unused_mut)]
    let mut m = m;
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the block is empty: it reads and writes no memory and changes no flag; it only
    // keeps the compiler from reasoning about m's value.
    unsafe {
        std::arch::asm!("/* {0} */", inout(reg) m, options(pure, nomem, nostack, preserves_flags));
    }
    m
}

/// A pair outside the small–small list (branch vector `r`, radii summing to `rs`, relative
/// velocity `dv` and ω R sum `rw`): its force and overlap δ if the spheres overlap, else
/// `None` with the history ξ reset.
#[inline(always)]
fn extra_pair<L: Law>(
    pp: &PairParams,
    r: DVec3,
    rs: f64,
    dv: DVec3,
    rw: DVec3,
    h: &mut DVec3,
    dt: f64,
) -> Option<(PairOut, f64)> {
    let r2 = r.length_squared();
    if r2 >= rs * rs {
        *h = DVec3::ZERO;
        return None;
    }
    let dist = r2.sqrt();
    let delta = rs - dist;
    Some((pair_force::<L>(pp, r, dist, delta, dv, rw, h, dt), delta))
}

/// The pairs of the block's particles with glued spheres, after its sphere pairs (see
/// [`crate::systems::broadphase::large::build_extra`] for why the sums keep their order).
fn glued_pairs<L: Law>(c: &Ctx, o: &mut BlockOut) {
    let history = <L::T as Tangential>::HISTORY;
    let mut dummy = DVec3::ZERO;
    let mut reaction = DVec3::ZERO;
    for (k, e) in o.glued.iter().enumerate() {
        let (a, g) = (e.a as usize, e.b as usize);
        debug_assert!(e.glued && a >= o.i0 && a - o.i0 < o.f.len());
        let (ra, rg) = (c.sp_radius[c.species[a] as usize], c.glued_radius[g]);
        let rs = ra + rg;
        let ka = c.kin.at(a);
        let r = ka.x - c.glued_x[g] - c.shifts[e.code as usize];
        let h = if history {
            &mut o.glued_hist[k]
        } else {
            &mut dummy
        };
        // ω R as the serial pass forms it with a glued partner (ω_g = 0), for the same bits:
        // adding the zero ω_g R_g turns a −0 component into +0 (v − v_g = v exactly)
        let rw = ka.w * ra + DVec3::ZERO * rg;
        let pp = &c.pair_glued[e.pp as usize];
        let Some((out, delta)) = extra_pair::<L>(pp, r, rs, ka.v, rw, h, c.dt) else {
            continue;
        };
        o.f[a - o.i0] += out.f;
        o.t[a - o.i0] -= out.c * ra;
        reaction -= out.f;
        if c.diag {
            o.diag.note(
                e.a,
                e.b,
                PartnerKind::Glued,
                delta / (2.0 * ra.min(rg)),
                out.f,
                r,
            );
        }
    }
    o.diag.glued_reaction = reaction;
}

/// One particle–wall pair: particle `a` (radius `ra`, at height `y`, velocity `v`, ω R
/// `rw`) against `wall`, or `None` (history reset) when it does not touch. Returns the pair
/// output, the overlap and the branch vector (wall contact point to the centre).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn wall_pair<L: Law>(
    pp: &PairParams,
    wall: &WallSpec,
    y: f64,
    ra: f64,
    v: DVec3,
    rw: DVec3,
    h: &mut DVec3,
    dt: f64,
) -> Option<(PairOut, f64, DVec3)> {
    let dist = wall_distance(wall, y);
    if dist >= ra || dist <= 0.0 {
        *h = DVec3::ZERO;
        return None;
    }
    let r = DVec3::new(0.0, y - wall.y, 0.0);
    let delta = ra - dist;
    Some((pair_force::<L>(pp, r, dist, delta, v, rw, h, dt), delta, r))
}

/// Walls whose reaction a block sums in locals (registers or its own stack) rather than in
/// its `Diag`'s heap buffer, which may share a cache line with another block's.
const LOCAL_WALLS: usize = 4;

/// The wall pairs of the block's particles, after their glued pairs.
fn block_walls<L: Law>(c: &Ctx, o: &mut BlockOut) {
    let history = <L::T as Tangential>::HISTORY;
    let mut dummy = DVec3::ZERO;
    // per wall: Σ −F over the block's pairs in list order, from +0 (either store)
    let mut local = [DVec3::ZERO; LOCAL_WALLS];
    o.diag
        .wall_reaction
        .iter_mut()
        .for_each(|r| *r = DVec3::ZERO);
    for (k, wp) in o.walls.iter().enumerate() {
        let a = wp.a as usize;
        debug_assert!(a >= o.i0 && a - o.i0 < o.f.len());
        let sp = c.species[a] as usize;
        let ra = c.sp_radius[sp];
        let h = if history {
            &mut o.wall_hist[k]
        } else {
            &mut dummy
        };
        let wall = &c.walls[wp.wall as usize];
        let pp = &c.wall_params[sp];
        let ka = c.kin.at(a);
        let Some((out, delta, r)) = wall_pair::<L>(pp, wall, ka.x.y, ra, ka.v, ka.w * ra, h, c.dt)
        else {
            continue;
        };
        o.f[a - o.i0] += out.f;
        o.t[a - o.i0] -= out.c * ra;
        match local.get_mut(wp.wall as usize) {
            Some(r) => *r -= out.f,
            None => o.diag.wall_reaction[wp.wall as usize] -= out.f,
        }
        if c.diag {
            o.diag.note(
                wp.a,
                wp.wall,
                PartnerKind::Wall,
                delta / (2.0 * ra),
                out.f,
                r,
            );
        }
    }
    for (r, l) in o.diag.wall_reaction.iter_mut().zip(local) {
        *r = l;
    }
}

/// The block loop compiled for AVX-512.
///
/// # Safety
/// The CPU must support AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn small_block_avx512<L: Law>(c: &Ctx, ss: &SsRefs, i0: usize, i1: usize, o: &mut BlockOut) {
    small_block_impl::<L>(c, ss, i0, i1, o)
}

/// The block loop compiled for AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn small_block_avx2<L: Law>(c: &Ctx, ss: &SsRefs, i0: usize, i1: usize, o: &mut BlockOut) {
    small_block_impl::<L>(c, ss, i0, i1, o)
}

/// Widest SIMD level of this CPU: 2 AVX-512, 1 AVX2, 0 baseline.
fn simd_level() -> u8 {
    use std::sync::OnceLock;
    static LEVEL: OnceLock<u8> = OnceLock::new();
    *LEVEL.get_or_init(|| {
        if std::env::var_os("GRANLIFT_NO_SIMD").is_some() {
            return 0;
        }
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return 2;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return 1;
            }
        }
        0
    })
}

/// The contact kernel this process runs, as [`simd_level`] chooses it at run time: `avx512f`,
/// `avx2` or `scalar` (no SIMD extension, or `GRANLIFT_NO_SIMD` set). Recorded in every
/// output's provenance.
pub fn simd_path() -> &'static str {
    match simd_level() {
        2 => "avx512f",
        1 => "avx2",
        _ => "scalar",
    }
}

/// Evaluate one block with the widest kernel this CPU has (all give the same bits).
fn small_block<L: Law>(c: &Ctx, ss: &SsRefs, i0: usize, i1: usize, o: &mut BlockOut) {
    match simd_level() {
        // SAFETY: the level was detected at run time.
        #[cfg(target_arch = "x86_64")]
        2 => unsafe { small_block_avx512::<L>(c, ss, i0, i1, o) },
        #[cfg(target_arch = "x86_64")]
        1 => unsafe { small_block_avx2::<L>(c, ss, i0, i1, o) },
        _ => small_block_impl::<L>(c, ss, i0, i1, o),
    }
}

/// Read-only parts of the small–small list.
struct SsRefs<'a> {
    start: &'a [u32],
    owner: &'a [u32],
    nin: &'a [u32],
    nbr: &'a [u32],
    block_start: &'a [u32],
}

/// Evaluate all contacts and add their forces to `st.f`, `st.t` (which hold gravity).
pub fn compute<L: Law>(
    st: &mut State,
    lists: &mut Lists,
    model: &Model,
    work: &mut ForceWork,
    diag: bool,
    end: Option<&FusedEnd>,
) {
    let nblocks = lists.ss.n_blocks();
    if work.diags.len() != nblocks + 1 {
        work.diags.resize_with(nblocks + 1, Diag::default);
    }
    if diag {
        for d in work.diags.iter_mut() {
            d.reset();
        }
    }
    work.diag_valid = diag;
    let nw = model.walls.len();
    for d in work.diags.iter_mut() {
        if d.wall_reaction.len() != nw {
            d.wall_reaction.resize(nw, DVec3::ZERO);
        }
    }
    let State {
        kin,
        f,
        t,
        radius,
        species,
        glued,
        x_ref,
        ..
    } = st;
    debug_assert!(
        radius
            .iter()
            .zip(species.iter())
            .all(|(&r, &s)| r == model.sp_radius[s as usize])
    );
    // the records by raw pointer: with the end of step, a block's thread updates its far
    // particles in place while the other blocks read theirs (`fused_end`)
    let n_kin = kin.len();
    let kin_w = SharedMut::new(kin);
    // SAFETY: `kin` is not used while the view is (only after the blocks, by the serial
    // pass); the fused end of step writes only records no other block reads.
    let kin_r = unsafe { KinView::from_raw(kin_w.as_ptr(), n_kin) };
    let c = Ctx {
        kin: kin_r,
        sp_radius: &model.sp_radius,
        species,
        glued_x: &glued.x,
        glued_radius: &glued.radius,
        pair_glued: &model.pair_glued,
        walls: &model.walls,
        wall_params: &model.wall_params,
        pair: &model.pair,
        ns: model.ns(),
        shifts: &lists.shifts,
        dt: model.dt,
        diag,
        prefetch: lists.prefetch_on(kin.len()),
    };
    let ss = &mut lists.ss;
    let refs = SsRefs {
        start: &ss.start,
        owner: &ss.owner,
        nin: &ss.nin,
        nbr: &ss.nbr,
        block_start: &ss.block_start,
    };
    let fp = SharedMut::new(f);
    let tp = SharedMut::new(t);
    let hp = SharedMut::new(&mut ss.hist);
    debug_assert_eq!(ss.shares.len(), nblocks);
    let shp = SharedMut::new(&mut ss.shares);
    let history = <L::T as Tangential>::HISTORY;
    let (extra, glued_start) = (&lists.extra, &lists.glued_start);
    assert!(glued_start.len() == nblocks + 1 && glued_start[nblocks] as usize <= extra.len());
    let ghp = SharedMut::new(&mut lists.extra_hist);
    let wall_start = &lists.wall_start;
    assert!(wall_start.len() == nblocks + 1 && wall_start[nblocks] as usize <= lists.walls.len());
    let walls = &lists.walls;
    let whp = SharedMut::new(&mut lists.wall_hist);
    let run_block = |b: usize, d: &mut Diag| {
        let (i0, i1) = (
            refs.block_start[b] as usize,
            refs.block_start[b + 1] as usize,
        );
        let (p0, p1) = (refs.start[i0] as usize, refs.start[i1] as usize);
        let (g0, g1) = (glued_start[b] as usize, glued_start[b + 1] as usize);
        let (w0, w1) = (wall_start[b] as usize, wall_start[b + 1] as usize);
        // SAFETY: blocks own disjoint slot ranges [i0, i1), pair ranges [p0, p1) (rows are
        // contiguous and ordered by slot), glued and wall pair ranges [g0, g1), [w0, w1)
        // (ordered by slot) and their share buffer b.
        let mut o = unsafe {
            BlockOut {
                i0,
                p0,
                f: fp.slice(i0, i1),
                t: tp.slice(i0, i1),
                hist: if history {
                    hp.slice(p0, p1)
                } else {
                    hp.slice(0, 0)
                },
                shares: &mut shp.slice(b, b + 1)[0].0,
                glued: &extra[g0..g1],
                glued_hist: if history {
                    ghp.slice(g0, g1)
                } else {
                    ghp.slice(0, 0)
                },
                walls: &walls[w0..w1],
                wall_hist: if history {
                    whp.slice(w0, w1)
                } else {
                    whp.slice(0, 0)
                },
                diag: d,
            }
        };
        small_block::<L>(&c, &refs, i0, i1, &mut o);
        glued_pairs::<L>(&c, &mut o);
        block_walls::<L>(&c, &mut o);
    };
    let (block_diags, _) = work.diags.split_at_mut(nblocks);
    if let Some(end) = end {
        // one block per thread (`fused_end::applies`): contacts, far end of step, all
        // blocks' contacts done, near end of step
        assert!(team::concurrent() == nblocks && !diag);
        let arrays = BlockArrays {
            kin: kin_w,
            species,
            x_ref,
            f: fp,
            t: tp,
            shares: shp,
            spans: &ss.share_span,
        };
        work.fused_split.resize_with(nblocks, Padded::default);
        let (dp, sp) = (
            SharedMut::new(block_diags),
            SharedMut::new(&mut work.fused_split[..]),
        );
        work.fused_passes += 1;
        let done = &work.blocks_done;
        done.store(0, Ordering::Relaxed);
        team::run(&|b, _| {
            let t0 = Instant::now();
            {
                // arrives even if the block panics, so the others do not wait forever
                let _arrive = Arrive(done);
                // SAFETY: thread b alone runs block b and writes diag b.
                run_block(b, unsafe { &mut dp.slice(b, b + 1)[0] });
                let t1 = t0.elapsed();
                // SAFETY: block b's particles are this thread's, their contacts done.
                unsafe { end.block(b, false, &arrays) };
                // SAFETY: written by this thread alone.
                unsafe { sp.slice(b, b + 1)[0].0.0 = t1.as_secs_f64() };
            }
            let tw = Instant::now();
            team::wait_for(done, nblocks);
            // SAFETY: written by this thread alone.
            unsafe { sp.slice(b, b + 1)[0].0.1 = tw.elapsed().as_secs_f64() };
            // SAFETY: every block's contacts and shares are done (Acquire in `wait_for`).
            unsafe { end.block(b, true, &arrays) };
        });
    } else if nblocks > 1 {
        let dp = SharedMut::new(block_diags);
        team::run_items(nblocks, &|b| {
            // SAFETY: each block runs once per pass, and block b alone writes diag b.
            let d = unsafe { &mut dp.slice(b, b + 1)[0] };
            run_block(b, d);
        });
    } else {
        for (b, d) in block_diags.iter_mut().enumerate() {
            run_block(b, d);
        }
    }
    // the cross shares are added to their particles by `integrate::finish`
    // serial pass: the large particles' pairs (with small, large and glued spheres), walls
    let mut dummy = DVec3::ZERO;
    // the blocks' glued reactions in block order, then the large spheres'
    let mut glued_reaction = work.diags[..nblocks]
        .iter()
        .fold(DVec3::ZERO, |s, d| s + d.glued_reaction);
    let d = &mut work.diags[nblocks];
    let n_glued = lists.glued_start[nblocks] as usize;
    for (k, e) in lists.extra.iter().enumerate().skip(n_glued) {
        let (a, b) = (e.a as usize, e.b as usize);
        let (xb, vb, wb, rb) = if e.glued {
            (glued.x[b], DVec3::ZERO, DVec3::ZERO, glued.radius[b])
        } else {
            (kin[b].x, kin[b].v, kin[b].w, radius[b])
        };
        let r = kin[a].x - xb - lists.shifts[e.code as usize];
        let ra = radius[a];
        let rs = ra + rb;
        let h = if history {
            &mut lists.extra_hist[k]
        } else {
            &mut dummy
        };
        let pp = if e.glued {
            &model.pair_glued[e.pp as usize]
        } else {
            &model.pair[e.pp as usize]
        };
        let (dv, rw) = (kin[a].v - vb, kin[a].w * ra + wb * rb);
        let Some((o, delta)) = extra_pair::<L>(pp, r, rs, dv, rw, h, model.dt) else {
            continue;
        };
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
    // the blocks' wall reactions in block order, then the serial pass's
    work.wall_reaction.clear();
    work.wall_reaction.resize(model.walls.len(), DVec3::ZERO);
    for bd in &work.diags[..nblocks] {
        for (r, b) in work.wall_reaction.iter_mut().zip(&bd.wall_reaction) {
            *r += *b;
        }
    }
    let d = &mut work.diags[nblocks];
    let n_block_walls = lists.wall_start[nblocks] as usize;
    for (k, wp) in lists.walls.iter().enumerate().skip(n_block_walls) {
        let a = wp.a as usize;
        let wall = &model.walls[wp.wall as usize];
        let ra = radius[a];
        let h = if history {
            &mut lists.wall_hist[k]
        } else {
            &mut dummy
        };
        let pp = &model.wall_params[species[a] as usize];
        let Some((o, delta, r)) = wall_pair::<L>(
            pp,
            wall,
            kin[a].x.y,
            ra,
            kin[a].v,
            kin[a].w * ra,
            h,
            model.dt,
        ) else {
            continue;
        };
        f[a] += o.f;
        t[a] -= o.c * ra;
        work.wall_reaction[wp.wall as usize] -= o.f;
        if diag {
            d.note(wp.a, wp.wall, PartnerKind::Wall, delta / (2.0 * ra), o.f, r);
        }
    }
}

/// Time the batched kernel alone on `n` synthetic Table 1 contacts (for benches): returns
/// seconds per contact.
pub fn time_kernel_batched(n: usize, reps: usize) -> f64 {
    use super::damping_eq8::Eq8Damping;
    use super::normal_hertz::Hertz;
    use super::tangential_eq9_history::Eq9History;
    use super::traits::LawOf;
    type Eq89 = LawOf<Hertz, Eq8Damping, Eq9History, false>;
    let pp = [PairParams {
        inv_4rstar: 200.0,
        kn: 6.41e4,
        cn: 0.2,
        kt: 18314.0,
        ct: 0.1,
        mu: 0.5,
        fn_min: f64::NEG_INFINITY,
    }];
    let mut b = Batch::new();
    for l in 0..LANES {
        let a = l as f64 * 0.1;
        b.rx[l] = 0.00499 - 1e-6 * a;
        b.ry[l] = 1e-5 * a;
        b.rz[l] = 2e-5;
        b.r2[l] = b.rx[l] * b.rx[l] + b.ry[l] * b.ry[l] + b.rz[l] * b.rz[l];
        b.rs[l] = 0.005;
        b.dvx[l] = -0.1;
        b.dvy[l] = 0.05 * a;
        b.hx[l] = 1e-7;
        b.hy[l] = 2e-7 * a;
    }
    b.n = LANES;
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        for _ in 0..n / LANES {
            #[cfg(target_arch = "x86_64")]
            {
                if simd_level() == 2 {
                    unsafe { kern512::<Eq89>(&mut b, &pp) };
                } else {
                    kernel_lanes::<Eq89, true>(&mut b, &pp, 1e-5);
                }
            }
            acc += b.fx[3];
            b.hx[0] = 1e-7;
        }
    }
    std::hint::black_box(acc);
    t0.elapsed().as_secs_f64() / (reps * (n / LANES) * LANES) as f64
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn kern512<L: Law>(b: &mut Batch, pp: &[PairParams]) {
    kernel_lanes::<L, true>(b, pp, 1e-5)
}

#[cfg(test)]
mod tests {
    use super::opaque_mask;

    #[test]
    fn the_opaque_mask_passes_every_bit_through() {
        for m in [0, u64::MAX, 1, 1 << 63, 0x0123_4567_89ab_cdef] {
            assert_eq!(opaque_mask(std::hint::black_box(m)), m);
        }
        // as the scan uses it on a history component: all ones keeps it, zero clears it
        let h = -1.25e-7_f64;
        let keep = |t: bool| opaque_mask((t as u64).wrapping_neg());
        assert_eq!(
            f64::from_bits(h.to_bits() & keep(true)).to_bits(),
            h.to_bits()
        );
        assert_eq!(f64::from_bits(h.to_bits() & keep(false)).to_bits(), 0);
    }
}
