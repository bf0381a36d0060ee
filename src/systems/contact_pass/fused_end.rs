//! The contact pass and the end of the step as one parallel pass, where each thread has
//! exactly one force block (chute25 on two threads).
//!
//! Separately, the contact pass (blocks) and the end-of-step pass (cross shares, closing
//! kick, next step's opening kick, drift, gravity and rebuild test: [`integrate::finish`])
//! each end in a join, so a step costs max(contact) + max(end of step) over the threads.
//! The blocks are placed at equal contact work, so the dilute top block has more particles
//! and its thread more end-of-step work: the join after the contacts makes the other thread
//! wait once for nothing. Here each thread, right after its block's contacts, does the end of
//! step of its block's *far* particles (those no other block reads or sends shares to, see
//! [`crate::systems::broadphase::pieces::plan`]) while the other threads are still on their contacts, then waits for
//! all blocks, then does its *near* particles (their shares added first). The step then
//! costs about the larger of the threads' sums of contacts and end of step. (A weight for
//! the end-of-step work in the block balance was measured and tilted the sums the other
//! way: docs/performance-log.md.)
//!
//! The far particles are updated in place while other blocks' contact scans run: those
//! scans read the records through a raw view ([`crate::state::KinView`]) and never a far
//! record of another block; forces and torques are the block's own. Every particle gets the
//! same operations in the same order as in [`integrate::finish`] (shares in block order, then
//! the update), the pieces and their partial rebuild tests are those of the unfused pass,
//! merged in piece order: the results are bit-identical to the unfused step and to any
//! thread count.
//!
//! Used only where it applies: a fused step (nothing observes the state), no tether between
//! contact and kick, no diagnostics, no large particles or serial-pass pairs (those are
//! evaluated after all blocks), one block per thread on a team of two or more. On many
//! blocks per thread (the large beds) it was measured to lose (docs/performance-log.md: the
//! second pass over scattered boundary particles costs more than the far ones save).

use super::forces::ForceWork;
use crate::scene::resolve::Model;
use crate::state::{Kin, State};
use crate::systems::broadphase::pair_list::CrossShare;
use crate::systems::broadphase::{Accum, Lists};
use crate::systems::integrate::{self, Finish, Update};
use crate::team::{self, Padded, SharedMut};
use glam::DVec3;

/// The end-of-step inputs taken out of the lists for the pass (the contact pass borrows the
/// lists mutably), put back after it.
struct Taken {
    pieces: Vec<(u32, u32)>,
    first: Vec<u32>,
    near: Vec<bool>,
    parts: Vec<Accum>,
}

/// The end of step of one block, for the contact pass to call on the block's thread.
pub struct FusedEnd<'a> {
    up: Update<'a>,
    pieces: &'a [(u32, u32)],
    first: &'a [u32],
    near: &'a [bool],
    parts: SharedMut<Accum>,
}

/// What the contact pass lends the end of step of a block: the arrays it reads, the
/// forces and torques, the blocks' share buffers and partner spans.
pub struct BlockArrays<'a> {
    pub kin: SharedMut<Kin>,
    pub species: &'a [u8],
    pub x_ref: &'a [DVec3],
    pub f: SharedMut<DVec3>,
    pub t: SharedMut<DVec3>,
    pub shares: SharedMut<Padded<Vec<CrossShare>>>,
    pub spans: &'a [(u32, u32)],
}

impl FusedEnd<'_> {
    /// The far (`near` false) or near pieces of block `b`.
    ///
    /// # Safety
    /// Block `b`'s particles must be the caller's alone, with its contacts done; for the
    /// near pieces every block's contacts must be done (and their shares visible to this
    /// thread) and no thread may still write a share buffer.
    pub unsafe fn block(&self, b: usize, near: bool, a: &BlockArrays) {
        for k in self.first[b] as usize..self.first[b + 1] as usize {
            if self.near[k] != near {
                continue;
            }
            let (p0, p1) = (self.pieces[k].0 as usize, self.pieces[k].1 as usize);
            // SAFETY: pieces are disjoint slot ranges of block b (the caller's), piece k's
            // partial test has one writer, and the share buffers (one per block, `spans`
            // as many) are read-only by now.
            unsafe {
                let (f, t) = (a.f.slice(p0, p1), a.t.slice(p0, p1));
                if near {
                    // shared, not `slice`: every thread reads all buffers now
                    let bufs: &[Padded<Vec<CrossShare>>] =
                        std::slice::from_raw_parts(a.shares.as_ptr(), a.spans.len());
                    integrate::add_shares_from(|o| &bufs[o].0, a.spans, p0, f, t);
                }
                self.parts.slice(k, k + 1)[0] =
                    self.up
                        .piece(p0, a.kin.slice(p0, p1), f, t, a.species, a.x_ref);
            }
        }
    }
}

/// Whether the coming contact pass over `l` and `st` can do the end of step too (see the
/// module doc): a fused step (`fuse`) without a tether system between contact and kick
/// (`tether`), one block per thread on a team that runs its parts concurrently, no large
/// particles and no serial-pass pairs.
pub fn applies(l: &Lists, st: &State, tether: bool, fuse: bool, diag: bool) -> bool {
    let nb = l.ss.n_blocks();
    fuse && !diag
        && l.built
        && !tether
        && nb >= 2
        && team::concurrent() == nb
        && st.n() == st.n_small
        && l.glued_start.last().map(|&g| g as usize) == Some(l.extra.len())
        && l.wall_start.last().map(|&w| w as usize) == Some(l.walls.len())
        && l.finish_first.len() == nb + 2
}

/// The contact pass with the end of step (mode [`Finish::KickAndStart`] with `g_next`) of
/// every block on its thread; the caller has checked [`applies`]. The partial times of the
/// threads are left in `forces.fused_split`.
pub fn contact_and_finish(
    st: &mut State,
    lists: &mut Lists,
    model: &Model,
    forces: &mut ForceWork,
    g_next: DVec3,
) {
    let n = st.n();
    let t_next = lists.elapsed(st.step + 1);
    let mut w = Taken {
        pieces: std::mem::take(&mut lists.finish_pieces),
        first: std::mem::take(&mut lists.finish_first),
        near: std::mem::take(&mut lists.finish_near),
        parts: std::mem::take(&mut lists.finish_parts),
    };
    assert!(w.pieces.last().map_or(0, |p| p.1 as usize) == n && w.near.len() == w.pieces.len());
    w.parts.clear();
    w.parts.resize(w.pieces.len(), Accum::default());
    let view = lists.take_rebuild_inputs();
    {
        let end = FusedEnd {
            up: Update::new(
                model,
                Finish::KickAndStart { g_next },
                view.view(),
                t_next,
                lists.prefetch_on(n),
            ),
            pieces: &w.pieces,
            first: &w.first,
            near: &w.near,
            parts: SharedMut::new(&mut w.parts),
        };
        super::evaluate(model.law, st, lists, model, forces, false, Some(&end));
    }
    lists.put_rebuild_inputs(view);
    let mut total = Accum::default();
    for p in &w.parts {
        total.merge(p);
    }
    let r = lists.decide(model.rebuild, &total, n, t_next);
    lists.set_precomputed(r);
    lists.finish_pieces = w.pieces;
    lists.finish_first = w.first;
    lists.finish_near = w.near;
    lists.finish_parts = w.parts;
}
