//! Velocity Verlet for translation and rotation (spheres: no gyroscopic term), split in the
//! two halves the schedule runs around the force evaluation:
//!
//! 1. [`kick_drift`]: v ← v + (F/m) dt/2, ω ← ω + (τ/I) dt/2, x ← x + v dt
//! 2. (forces at the new positions, with the half-step velocities)
//! 3. [`finish`]: v ← v + (F/m) dt/2, ω ← ω + (τ/I) dt/2 (after adding the cross-block
//!    force shares; fused with step 1 of the next step when nothing observes in between)
//!
//! I = 2/5 m r². The synchronized variant differs only in the contact kinematics (see
//! [`crate::contact::kernel`]); the update order here is the same for both.
//! Glued spheres are not in these arrays and are never integrated.

use crate::scene::resolve::Model;
use crate::state::{Kin, State};
use crate::systems::broadphase::pair_list::{CrossShare, SsList};
use crate::systems::broadphase::{Accum, RebuildView};
use crate::systems::prefetch;
use crate::team::{self, SharedMut};
use glam::DVec3;

fn per_species(model: &Model) -> (&[f64], &[f64]) {
    (&model.sp_inv_mass, &model.sp_inv_inertia)
}

/// First half kick and drift (on the thread team for large beds; per particle, so the bits
/// do not depend on it).
pub fn kick_drift(st: &mut State, model: &Model) {
    let (im, ii) = per_species(model);
    let h = 0.5 * model.dt;
    let dt = model.dt;
    let (f, t, species) = (&st.f, &st.t, &st.species);
    team::for_each_mut(
        crate::systems::parallel_pass(st.kin.len()),
        &mut st.kin,
        |k, kin| {
            let s = species[k] as usize;
            kin.v += f[k] * (im[s] * h);
            kin.w += t[k] * (ii[s] * h);
            kin.x += kin.v * dt;
        },
    );
}

/// What [`finish`] does after adding the cross-block force shares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Finish {
    /// Gather only (the forces of a fresh start).
    Gather,
    /// Gather and the closing half kick of the step.
    Kick,
    /// Gather, the closing half kick, and the next step's opening half kick, drift and
    /// gravity (F = m g_next, τ = 0), with the rebuild test of the new positions: one pass
    /// over the particles instead of four. The operations and their order per particle are
    /// those of `kick`, `kick_drift` and `gravity::apply`, so the bits do not depend on
    /// whether a step was fused.
    KickAndStart { g_next: DVec3 },
}

/// Add the recorded cross-pair shares on particles `[a, a + f.len())` (the partner gets −f
/// and its torque), block by block in list order: every particle's shares in the same order
/// for any split of the particles.
fn add_shares(ss: &SsList, a: usize, f: &mut [DVec3], t: &mut [DVec3]) {
    add_shares_from(|b| &ss.shares[b].0, &ss.share_span, a, f, t)
}

/// [`add_shares`] from the share buffers `bufs(b)` of the blocks with partner spans `spans`.
#[inline]
pub(crate) fn add_shares_from<'s>(
    bufs: impl Fn(usize) -> &'s [CrossShare],
    spans: &[(u32, u32)],
    a: usize,
    f: &mut [DVec3],
    t: &mut [DVec3],
) {
    let b = a + f.len();
    for (blk, &(lo, hi)) in spans.iter().enumerate() {
        // a block whose partners all lie elsewhere is not read (it may be another core's)
        if hi as usize <= a || lo as usize >= b {
            continue;
        }
        for s in bufs(blk) {
            let j = s.j as usize;
            if j >= a && j < b {
                f[j - a] -= s.f;
                t[j - a] += s.t;
            }
        }
    }
}

/// Records of x, v, ω asked for ahead of the end-of-step pass (about 2.3 KB), where the
/// contact scan prefetches too ([`crate::systems::broadphase::Lists::prefetch_on`]). The pass
/// streams one 72 B record per particle where it streamed three arrays of 24 B, and the
/// hardware prefetcher, which runs a fixed number of lines ahead of each stream, then covers
/// a third of the time: without this the pass took 1.24 / 1.22 × as long at 1M / 256k on
/// one thread (1M, `bench --tile-from RUN --steps 200`: 3.37–3.46 s against 2.65–2.74 s of
/// 200 steps with the three arrays; 2.58–2.65 s with it; 256k: 8, 16, 32, 64, 128 records
/// ahead 1.46, 1.38, 1.32–1.41, 1.39, 1.39 s against 1.64 without).
const RECORDS_AHEAD: usize = 32;

/// What the end-of-step update of one particle needs besides its own arrays.
pub(crate) struct Update<'a> {
    im: &'a [f64],
    ii: &'a [f64],
    mass: &'a [f64],
    h: f64,
    dt: f64,
    mode: Finish,
    kind: crate::scene::schema::Rebuild,
    t_next: f64,
    ahead: bool,
    test: RebuildView<'a>,
}

impl<'a> Update<'a> {
    pub(crate) fn new(
        model: &'a Model,
        mode: Finish,
        test: RebuildView<'a>,
        t_next: f64,
        ahead: bool,
    ) -> Self {
        let (im, ii) = per_species(model);
        Update {
            im,
            ii,
            mass: &model.sp_mass,
            h: 0.5 * model.dt,
            dt: model.dt,
            mode,
            kind: model.rebuild,
            t_next,
            ahead,
            test,
        }
    }

    /// The update of the particles `[a0, a0 + kin.len())`, in place; returns the piece's
    /// part of the rebuild test.
    #[inline(always)]
    pub(crate) fn piece(
        &self,
        a0: usize,
        kin: &mut [Kin],
        f: &mut [DVec3],
        t: &mut [DVec3],
        species: &[u8],
        x_ref: &[DVec3],
    ) -> Accum {
        let mut acc = Accum::default();
        if self.mode == Finish::Gather {
            return acc;
        }
        let n = kin.len();
        let (f, t) = (&mut f[..n], &mut t[..n]);
        let (sp_of, x_ref) = (&species[a0..a0 + n], &x_ref[a0..a0 + n]);
        let (im, ii, h, dt) = (self.im, self.ii, self.h, self.dt);
        for k in 0..n {
            if self.ahead {
                prefetch::record(kin.as_ptr(), k + RECORDS_AHEAD);
            }
            let mut q = kin[k];
            let sp = sp_of[k] as usize;
            let (fk, tk) = (f[k], t[k]);
            q.v += fk * (im[sp] * h);
            q.w += tk * (ii[sp] * h);
            if let Finish::KickAndStart { g_next } = self.mode {
                q.v += fk * (im[sp] * h);
                q.w += tk * (ii[sp] * h);
                q.x += q.v * dt;
                f[k] = g_next * self.mass[sp];
                t[k] = DVec3::ZERO;
                self.test
                    .accumulate(self.kind, a0 + k, q.x - x_ref[k], self.t_next, &mut acc);
            }
            kin[k] = q;
        }
        acc
    }
}

/// The end of a step: cross-block force shares, half kick, and optionally the next step's
/// start (see [`Finish`]).
pub fn finish(
    st: &mut State,
    lists: &mut crate::systems::broadphase::Lists,
    model: &Model,
    mode: Finish,
) {
    let n = st.n();
    let ns = st.n_small;
    let kind = model.rebuild;
    let t_next = lists.elapsed(st.step + 1);
    let State {
        kin,
        f,
        t,
        species,
        x_ref,
        ..
    } = st;
    let mut parts = std::mem::take(&mut lists.finish_parts);
    let (pieces, first) = (&lists.finish_pieces, &lists.finish_first);
    // the threads' slices below trust the pieces to tile [0, n) and the blocks [0, ns)
    let covered = pieces.last().map_or(0, |p| p.1 as usize);
    assert!(
        covered == n
            && first.len() == lists.ss.n_blocks() + 2
            && lists.ss.block_start.last() == Some(&(ns as u32)),
        "the end-of-step pass before the lists were built for these particles"
    );
    let ss = &lists.ss;
    // ahead where the contact scan prefetches too (the particles outgrow the caches)
    let up = Update::new(
        model,
        mode,
        lists.rebuild_view(),
        t_next,
        lists.prefetch_on(n),
    );
    let (species, x_ref) = (&species[..], &x_ref[..]);
    // one partial accumulation per piece, merged in piece order
    parts.clear();
    parts.resize(pieces.len(), Accum::default());
    let nb = first.len() - 2;
    if nb > 1 && team::threads() > 1 {
        // nb > 1: the lists are built, with nb + 1 block boundaries
        let small = |b: usize| ss.block_start[b] as usize;
        let kp = SharedMut::new(kin);
        let (fp, tp, pp) = (
            SharedMut::new(f),
            SharedMut::new(t),
            SharedMut::new(&mut parts),
        );
        // a static split, not `team::run_items`: the cross shares are added per thread
        // range; per block, every source block's share buffer would be scanned once for each
        // block its partners span (wide along the cell curve), which made this pass 1.7×
        // slower at 1M on two threads
        team::run(&|tid, nt| {
            // the blocks whose contacts this thread computed (without stealing in the
            // contact pass), and the large particles last
            let r = team::share(tid, nt, nb);
            let (a, b) = (small(r.start), small(r.end));
            // SAFETY: the particles [a, b) of the thread's blocks are its alone; the
            // slices end before the piece slices below are made.
            unsafe { add_shares(ss, a, fp.slice(a, b), tp.slice(a, b)) };
            let mut mine = first[r.start] as usize..first[r.end] as usize;
            if tid + 1 == nt {
                mine.end = first[nb + 1] as usize;
            }
            for k in mine {
                let (a, b) = (pieces[k].0 as usize, pieces[k].1 as usize);
                // SAFETY: pieces are disjoint particle ranges within n, and piece k's
                // partial sum is written by the one thread that does piece k.
                unsafe {
                    pp.slice(k, k + 1)[0] = up.piece(
                        a,
                        kp.slice(a, b),
                        fp.slice(a, b),
                        tp.slice(a, b),
                        species,
                        x_ref,
                    );
                }
            }
        });
    } else {
        add_shares(ss, 0, &mut f[..ns], &mut t[..ns]);
        for (k, p) in parts.iter_mut().enumerate() {
            let (a, b) = (pieces[k].0 as usize, pieces[k].1 as usize);
            *p = up.piece(
                a,
                &mut kin[a..b],
                &mut f[a..b],
                &mut t[a..b],
                species,
                x_ref,
            );
        }
    }
    let mut total = Accum::default();
    for p in &parts {
        total.merge(p);
    }
    lists.finish_parts = parts;
    if matches!(mode, Finish::KickAndStart { .. }) {
        let r = lists.decide(kind, &total, n, t_next);
        lists.set_precomputed(r);
    }
}
