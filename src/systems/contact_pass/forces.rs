//! The contact pass: evaluates every contact of the lists with the scene's law and adds the
//! forces and torques to the particles. This file is the threaded block pass (one task per
//! force block, or one per thread with the fused end of step, then the serial pass); its parts
//! are the candidate scan ([`super::scan`]), the SIMD batch ([`super::batch`]) and its
//! assembly ([`super::batch_assembly`]), the glued-sphere and wall pass
//! ([`super::glued_and_walls`]), all over the plain data of [`super::pass_data`], writing the
//! diagnostics of [`super::work`].
//!
//! Order of summation (fixed by the lists, independent of the thread count):
//! 1. small–small pairs, block by block (the force blocks of the list, `Neighbour::block`
//!    slots on average, in parallel): a block owns the forces of its slots; a touching pair
//!    whose partner lies in another block records the partner's share
//!    ([`crate::systems::broadphase::pair_list::CrossShare`]) in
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

pub use super::bench_timer::time_kernel_batched;
use super::glued_and_walls;
use super::pass_data::{BlockOut, Ctx, Rows, SsRefs};
use super::scan::small_block;
use super::work::{Arrive, Diag};
pub use super::work::{ForceWork, PartnerKind};
use crate::contact::rolling::Rolling;
use crate::contact::traits::{Law, Tangential};
use crate::scene::resolve::Model;
use crate::state::{KinView, State};
use crate::systems::broadphase::Lists;
use crate::systems::contact_pass::fused_end::{BlockArrays, FusedEnd};
use crate::team::{self, Padded, SharedMut};
use std::sync::atomic::Ordering;
use std::time::Instant;

use glam::DVec3;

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
    let rhp = SharedMut::new(&mut lists.ss_rhist);
    debug_assert_eq!(ss.shares.len(), nblocks);
    let shp = SharedMut::new(&mut ss.shares);
    let history = <L::T as Tangential>::HISTORY;
    let roll_history = <L::R as Rolling>::HISTORY;
    let (extra, glued_start) = (&lists.extra, &lists.glued_start);
    // the history columns the blocks slice without bounds checks hold one entry per pair
    assert!(!history || (ss.hist.len() == ss.nbr.len() && lists.extra_hist.len() == extra.len()));
    assert!(
        !roll_history
            || (lists.ss_rhist.len() == ss.nbr.len()
                && lists.extra_rhist.len() == extra.len()
                && lists.wall_rhist.len() == lists.walls.len())
    );
    assert!(glued_start.len() == nblocks + 1 && glued_start[nblocks] as usize <= extra.len());
    let ghp = SharedMut::new(&mut lists.extra_hist);
    let ghrp = SharedMut::new(&mut lists.extra_rhist);
    let wall_start = &lists.wall_start;
    assert!(wall_start.len() == nblocks + 1 && wall_start[nblocks] as usize <= lists.walls.len());
    let walls = &lists.walls;
    let whp = SharedMut::new(&mut lists.wall_hist);
    let whrp = SharedMut::new(&mut lists.wall_rhist);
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
                rows: Rows {
                    i0,
                    f: fp.slice(i0, i1),
                    t: tp.slice(i0, i1),
                },
                p0,
                hist: column(history, hp, p0, p1),
                rhist: column(roll_history, rhp, p0, p1),
                shares: &mut shp.slice(b, b + 1)[0].0,
                glued: &extra[g0..g1],
                glued_hist: column(history, ghp, g0, g1),
                glued_rhist: column(roll_history, ghrp, g0, g1),
                walls: &walls[w0..w1],
                wall_hist: column(history, whp, w0, w1),
                wall_rhist: column(roll_history, whrp, w0, w1),
                diag: d,
            }
        };
        small_block::<L>(&c, &refs, i0, i1, &mut o);
        let BlockOut {
            rows,
            glued,
            glued_hist,
            glued_rhist,
            walls,
            wall_hist,
            wall_rhist,
            diag,
            ..
        } = &mut o;
        diag.glued_reaction = glued_and_walls::sphere_pairs::<L>(
            &c,
            glued,
            glued_hist,
            glued_rhist,
            rows,
            DVec3::ZERO,
            diag,
        );
        // the block's wall reactions start from +0
        let mut reaction = std::mem::take(&mut diag.wall_reaction);
        reaction.iter_mut().for_each(|r| *r = DVec3::ZERO);
        glued_and_walls::wall_pairs::<L>(
            &c,
            walls,
            wall_hist,
            wall_rhist,
            rows,
            &mut reaction,
            diag,
        );
        diag.wall_reaction = reaction;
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
    let mut rows = Rows { i0: 0, f, t };
    // the blocks' glued reactions in block order, then the large spheres'
    let glued_reaction = work.diags[..nblocks]
        .iter()
        .fold(DVec3::ZERO, |s, d| s + d.glued_reaction);
    let d = &mut work.diags[nblocks];
    let n_glued = lists.glued_start[nblocks] as usize;
    let hist = tail(history, &mut lists.extra_hist, n_glued);
    let rhist = tail(roll_history, &mut lists.extra_rhist, n_glued);
    let pairs = &lists.extra[n_glued..];
    work.glued_reaction =
        glued_and_walls::sphere_pairs::<L>(&c, pairs, hist, rhist, &mut rows, glued_reaction, d);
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
    let hist = tail(history, &mut lists.wall_hist, n_block_walls);
    let rhist = tail(roll_history, &mut lists.wall_rhist, n_block_walls);
    let pairs = &lists.walls[n_block_walls..];
    glued_and_walls::wall_pairs::<L>(
        &c,
        pairs,
        hist,
        rhist,
        &mut rows,
        &mut work.wall_reaction,
        d,
    );
}

/// `[a, b)` of a history column for a law that keeps it (`on`), else an empty slice.
///
/// # Safety
/// As [`SharedMut::slice`]: no other live slice of the column overlaps `[a, b)`.
#[inline(always)]
unsafe fn column<'a>(on: bool, m: SharedMut<DVec3>, a: usize, b: usize) -> &'a mut [DVec3] {
    // SAFETY: the caller's
    unsafe { if on { m.slice(a, b) } else { m.slice(0, 0) } }
}

/// `v[from..]` for a law that keeps this history column (`on`), else an empty slice.
fn tail(on: bool, v: &mut [DVec3], from: usize) -> &mut [DVec3] {
    if on { &mut v[from..] } else { &mut [] }
}
