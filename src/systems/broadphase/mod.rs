//! Broadphase: the cell grid, the Verlet lists with a skin and periodic images, the rebuild
//! test, and the reordering of particles along the cell (Morton) order at every rebuild.
//! Contact histories survive rebuilds: the small–small ones follow their pairs by slot
//! through the re-sort ([`history_carry`]), the others (and all of them when the particles
//! change: insertion, checkpoint restore) go by particle id ([`history_stash`]).
//!
//! The lists are workspace: they are a deterministic function of the reference positions
//! `State::x_ref` (and the particle order at the build), so a checkpoint can rebuild them
//! exactly.

pub mod cell_grid;
pub mod counting_sort;
pub mod history_carry;
pub mod history_stash;
pub mod large;
pub mod pair_list;

use crate::scene::resolve::Model;
use crate::scene::schema::Rebuild;
use crate::state::{Centre, PermuteScratch, State};
use crate::systems::team::{self, SharedMut};
use cell_grid::CellGrid;
use glam::DVec3;
use history_stash::{HistoryStash, WALL_KEY};
use large::{ExtraPair, WallPair, build_extra, build_walls};
use pair_list::{J_MASK, SsList, shift_table};

/// Smallest and largest y of `x` (∞, −∞ when empty), on the team for many points.
pub fn y_range<P: Centre + Sync>(x: &[P]) -> (f64, f64) {
    let range = |r: std::ops::Range<usize>| {
        x[r].iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                let y = p.centre().y;
                (lo.min(y), hi.max(y))
            })
    };
    team::reduce(
        team::worth(x.len()),
        x.len(),
        (f64::INFINITY, f64::NEG_INFINITY),
        range,
        |a, b| (a.0.min(b.0), a.1.max(b.1)),
    )
}

/// The mean u_x profile measured at a list build: values at bin centres y0 + (k + ½) dy,
/// linear in between, constant beyond; `g` its largest slope [1/s].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AdvectProfile {
    pub y0: f64,
    pub dy: f64,
    pub u: Vec<f64>,
    pub g: f64,
}

impl AdvectProfile {
    /// Measure the profile of the mobile particles in bins of `dy`.
    pub fn measure(st: &State, dy: f64) -> AdvectProfile {
        let (lo, hi) = y_range(&st.kin);
        if !lo.is_finite() {
            return AdvectProfile {
                y0: 0.0,
                dy,
                u: vec![0.0],
                g: 0.0,
            };
        }
        let nb = ((((hi - lo) / dy).floor() as usize) + 1).min(100_000);
        let (mut sum, mut cnt) = (vec![0.0; nb], vec![0u32; nb]);
        for k in &st.kin {
            let (p, v) = (k.x, k.v);
            let k = (((p.y - lo) / dy) as usize).min(nb - 1);
            sum[k] += v.x;
            cnt[k] += 1;
        }
        let mut u = vec![0.0; nb];
        let mut last = None;
        for k in 0..nb {
            if cnt[k] > 0 {
                u[k] = sum[k] / cnt[k] as f64;
                last = Some(u[k]);
            } else {
                u[k] = last.unwrap_or(0.0);
            }
        }
        let g = u
            .windows(2)
            .map(|w| (w[1] - w[0]).abs() / dy)
            .fold(0.0, f64::max);
        AdvectProfile { y0: lo, dy, u, g }
    }

    /// U(y) [m/s].
    #[inline]
    pub fn at(&self, y: f64) -> f64 {
        let s = (y - self.y0) / self.dy - 0.5;
        if s <= 0.0 {
            return self.u[0];
        }
        let k = s.floor() as usize;
        if k + 1 >= self.u.len() {
            return *self.u.last().unwrap_or(&0.0);
        }
        let f = s - k as f64;
        self.u[k] + f * (self.u[k + 1] - self.u[k])
    }
}

/// Running maxima (and the sum, for MeanFlow) of the rebuild test.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Accum {
    pub m: f64,
    pub near: f64,
    pub ydev: f64,
    pub sum: DVec3,
}

impl Accum {
    /// Combine two partial accumulations (maxima and a sum in a fixed order).
    pub fn merge(&mut self, o: &Accum) {
        self.m = self.m.max(o.m);
        self.near = self.near.max(o.near);
        self.ydev = self.ydev.max(o.ydev);
        self.sum += o.sum;
    }
}

/// The per-particle inputs of the rebuild test (see [`Lists::needs_rebuild`]).
#[derive(Debug, Clone, Copy)]
pub struct RebuildView<'a> {
    pub near: &'a [bool],
    pub u_adv: &'a [f64],
    pub common: DVec3,
}

/// The rebuild test's inputs while out of the lists ([`Lists::take_rebuild_inputs`]).
#[derive(Debug)]
pub struct RebuildInputs {
    near: Vec<bool>,
    u_adv: Vec<f64>,
    common: DVec3,
}

impl RebuildInputs {
    pub fn view(&self) -> RebuildView<'_> {
        RebuildView {
            near: &self.near,
            u_adv: &self.u_adv,
            common: self.common,
        }
    }
}

impl RebuildView<'_> {
    /// Add particle `a` with displacement `d` = x − x_ref to the rebuild test.
    #[inline(always)]
    pub fn accumulate(&self, kind: Rebuild, a: usize, d: DVec3, t: f64, acc: &mut Accum) {
        match kind {
            Rebuild::Displacement => acc.m = acc.m.max(d.length_squared()),
            Rebuild::MeanFlow => {
                acc.sum += d;
                acc.m = acc.m.max((d - self.common).length_squared());
                if self.near[a] {
                    acc.near = acc.near.max(d.length_squared());
                }
                acc.ydev = acc.ydev.max(d.y.abs());
            }
            Rebuild::Advected => {
                let dx = d.x - self.u_adv[a] * t;
                acc.m = acc.m.max(dx * dx + d.y * d.y + d.z * d.z);
                if self.near[a] {
                    acc.near = acc.near.max(d.length_squared());
                }
                acc.ydev = acc.ydev.max(d.y.abs());
            }
        }
    }
}

/// Threads for a pass over `rows` list rows: the team when it is [`team::worth`] it.
fn rows_threads(rows: usize) -> usize {
    if team::worth(rows) {
        team::threads()
    } else {
        1
    }
}

/// All neighbour lists and their bookkeeping.
#[derive(Debug, Default)]
pub struct Lists {
    pub grid: CellGrid,
    pub ss: SsList,
    /// Pairs outside the small–small list: first those of small particles with glued
    /// spheres (by particle), then those of the large spheres ([`build_extra`]).
    pub extra: Vec<ExtraPair>,
    pub extra_hist: Vec<DVec3>,
    /// Per force block (blocks + 1): where its particles' glued pairs start in `extra`; the
    /// last is where the large spheres' pairs start.
    pub glued_start: Vec<u32>,
    /// Particle–wall candidates: first those the force blocks evaluate, by particle, then
    /// the serial pass's ([`build_walls`]).
    pub walls: Vec<WallPair>,
    pub wall_hist: Vec<DVec3>,
    /// Per force block (blocks + 1): where its particles' wall pairs start in `walls`; the
    /// last is where the serial pass's start.
    pub wall_start: Vec<u32>,
    /// Per small slot: whether it has a pair with a large sphere (workspace of the build).
    large_partner: Vec<bool>,
    /// Image shift vectors by code.
    pub shifts: [DVec3; 9],
    pub skin: f64,
    pub block: usize,
    pub history: bool,
    /// Prefetch in the contact scan: `None` decides by the particles per thread
    /// ([`crate::systems::contact::prefetch::wanted`]); results are the same either way.
    pub prefetch: Option<bool>,
    /// Rebuilds done so far.
    pub rebuilds: u64,
    /// Step of the last rebuild.
    pub last_build_step: u64,
    /// Whether the list has been built at all.
    pub built: bool,
    /// Per slot: whether the particle is near a glued sphere or a wall (then its absolute
    /// displacement is bounded by the skin too).
    near: Vec<bool>,
    /// Common displacement of the MeanFlow test (the previous step's mean).
    common: DVec3,
    /// The mean-flow profile of the Advected test (state: a checkpoint carries it).
    pub advect: Option<AdvectProfile>,
    /// U(y_ref) per slot for the Advected test.
    u_adv: Vec<f64>,
    /// Largest contact distance between mobile particles [m].
    c_max: f64,
    /// The rebuild verdict already computed for the coming step (fused integration).
    precomputed: Option<bool>,
    /// Vertical travel allowed to particles far from immobile objects [m].
    margin: f64,
    /// Time step [s].
    dt: f64,
    stash: HistoryStash,
    perm: Vec<u32>,
    counts: Vec<u32>,
    scratch: PermuteScratch,
    /// The previous list's rows during a rebuild, for the carry of the histories by slot
    /// (workspace, see [`history_carry`]).
    prev: history_carry::PrevRows,
    /// Per-thread buffers of the history stash (workspace).
    stash_parts: Vec<Vec<(u32, u32, DVec3)>>,
    /// Per-piece partial sums of the end-of-step pass (workspace).
    pub finish_parts: Vec<Accum>,
    /// Slot ranges of the pieces of the end-of-step pass, and each block's first piece,
    /// made at each build (workspace, see `integrate::plan`).
    pub finish_pieces: Vec<(u32, u32)>,
    pub finish_first: Vec<u32>,
    /// Per piece: whether it is *near* (see `integrate::plan`).
    pub finish_near: Vec<bool>,
    /// Workspace of `integrate::plan`.
    span_tmp: Vec<(u32, u32)>,
}

impl Lists {
    pub fn new(model: &Model, history: bool) -> Lists {
        Lists {
            shifts: shift_table(model.lx, model.lz),
            skin: model.skin,
            block: model.block,
            history,
            margin: 2.0 * model.d_ref,
            dt: model.dt,
            ..Default::default()
        }
    }

    /// Whether the contact scan over `n` particles prefetches its partners: the override
    /// [`Self::prefetch`], else by particles per thread
    /// ([`crate::systems::contact::prefetch::wanted`]).
    pub fn prefetch_on(&self, n: usize) -> bool {
        self.prefetch
            .unwrap_or_else(|| crate::systems::contact::prefetch::wanted(n))
    }

    /// Neighbour-list entries per mobile particle (half list, all kinds).
    pub fn entries_per_particle(&self, n: usize) -> f64 {
        (self.ss.n_pairs() + self.extra.len() + self.walls.len()) as f64 / n.max(1) as f64
    }

    /// Stash every non-zero history by particle id (the small–small rows too when `rows`:
    /// in parallel, into one buffer per thread, concatenated in row order).
    fn stash_histories(&mut self, st: &State, rows: bool) {
        self.stash.clear();
        if !self.history || !self.built {
            return;
        }
        let ss = &self.ss;
        let rows = if rows {
            st.n_small.min(ss.start.len().saturating_sub(1))
        } else {
            0
        };
        let nt = rows_threads(rows);
        if self.stash_parts.len() < nt {
            self.stash_parts.resize_with(nt, Vec::new);
        }
        let pp = SharedMut::new(&mut self.stash_parts[..nt]);
        let collect = |tid: usize, m: usize| {
            // SAFETY: part `tid` belongs to thread `tid` alone.
            let part = unsafe { &mut pp.slice(tid, tid + 1)[0] };
            part.clear();
            for i in team::share(tid, m, rows) {
                for p in ss.start[i] as usize..ss.start[i + 1] as usize {
                    let h = ss.hist[p];
                    if h != DVec3::ZERO {
                        let j = (ss.nbr[p] & J_MASK) as usize;
                        history_stash::push_pair(part, st.id[i], st.id[j], h);
                    }
                }
            }
        };
        team::run_if(nt > 1, &collect);
        for part in &self.stash_parts[..nt] {
            self.stash.extend(part);
        }
        for (e, &h) in self.extra.iter().zip(&self.extra_hist) {
            if h != DVec3::ZERO {
                if e.glued {
                    self.stash
                        .push(st.id[e.a as usize], st.glued.id[e.b as usize], h);
                } else {
                    self.stash
                        .push_pair(st.id[e.a as usize], st.id[e.b as usize], h);
                }
            }
        }
        for (w, &h) in self.walls.iter().zip(&self.wall_hist) {
            if h != DVec3::ZERO {
                self.stash.push(st.id[w.a as usize], WALL_KEY - w.wall, h);
            }
        }
    }

    /// Put stashed histories onto the new lists (onto the small–small rows too when `rows`).
    fn restore_histories(&mut self, st: &State, rows: bool) {
        self.extra_hist.clear();
        self.wall_hist.clear();
        if !self.history {
            return;
        }
        self.extra_hist.resize(self.extra.len(), DVec3::ZERO);
        self.wall_hist.resize(self.walls.len(), DVec3::ZERO);
        if self.stash.is_empty() {
            return;
        }
        self.stash.finish(st.slot_of_id.len());
        let ss = &mut self.ss;
        let (start, nbr, stash) = (&ss.start, &ss.nbr, &self.stash);
        let hp = SharedMut::new(&mut ss.hist);
        let ns = st.n_small;
        let look = |tid: usize, m: usize| {
            let r = team::share(tid, m, ns);
            let (a, b) = (start[r.start] as usize, start[r.end] as usize);
            // SAFETY: the entries of the rows of thread `tid`, [a, b), are its alone.
            let hist = unsafe { hp.slice(a, b) };
            for i in r {
                let idi = st.id[i];
                for p in start[i] as usize..start[i + 1] as usize {
                    let j = (nbr[p] & J_MASK) as usize;
                    hist[p - a] = stash.get(idi, st.id[j]);
                }
            }
        };
        if rows {
            team::run_if(team::worth(ns), &look);
        }
        for (e, h) in self.extra.iter().zip(self.extra_hist.iter_mut()) {
            let partner = if e.glued {
                st.glued.id[e.b as usize]
            } else {
                st.id[e.b as usize]
            };
            *h = self.stash.get(st.id[e.a as usize], partner);
        }
        for (w, h) in self.walls.iter().zip(self.wall_hist.iter_mut()) {
            *h = self.stash.get(st.id[w.a as usize], WALL_KEY - w.wall);
        }
    }

    /// Rebuild everything from the current positions: wrap, sort along the cell order,
    /// build the lists, carry the histories over.
    ///
    /// The small–small histories follow their pairs by slot through the re-sort
    /// ([`history_carry`]); the glued, wall and large-sphere pairs' go through the id-keyed
    /// stash.
    pub fn rebuild(&mut self, st: &mut State, model: &Model) {
        let ns = st.n_small;
        let by_slot = self.history
            && self.built
            && self.ss.start.len() == ns + 1
            && self.ss.hist.len() == self.ss.nbr.len();
        self.stash_histories(st, !by_slot);
        if by_slot {
            self.ss.swap_rows(&mut self.prev);
        }
        st.wrap_centres(model.lx, model.lz);
        self.build_from_current(st, model);
        if by_slot {
            let ss = &mut self.ss;
            history_carry::carry(
                &mut self.prev,
                &self.perm,
                &ss.start,
                &ss.nbr,
                &mut ss.hist,
                team::worth(ns),
            );
        }
        self.restore_histories(st, !by_slot);
    }

    /// Rebuild from the current positions (any order) with the given exported histories
    /// (owner id, partner key, ξ), e.g. after particles were added or moved.
    pub fn rebuild_with_history(
        &mut self,
        st: &mut State,
        model: &Model,
        history: &[(u32, u32, DVec3)],
    ) {
        st.wrap_centres(model.lx, model.lz);
        self.build_from_current(st, model);
        self.stash.clear();
        if self.history {
            let n_mobile_ids = st.slot_of_id.len() as u32;
            for &(o, p, h) in history {
                // mobile partners are looked up from either side
                if p < n_mobile_ids && st.slot_of_id[p as usize] != u32::MAX {
                    self.stash.push_pair(o, p, h);
                } else {
                    self.stash.push(o, p, h);
                }
            }
        }
        self.restore_histories(st, true);
    }

    /// Build the lists taking the current positions as reference (positions already wrapped):
    /// sorts the small particles by cell. Histories are cleared.
    fn build_from_current(&mut self, st: &mut State, model: &Model) {
        let ns = st.n_small;
        self.advect = Some(AdvectProfile::measure(st, model.d_ref));
        let (cut, max_layers) = self.cell_size(st, model);
        // the centres into x_ref (the grid sorts a plain array of them), then again in the
        // new order after the permutation
        let take_centres = |st: &mut State| {
            let State { kin, x_ref, .. } = st;
            x_ref.resize(kin.len(), DVec3::ZERO);
            team::for_each_mut(team::worth(ns), x_ref, |a, r| *r = kin[a].x);
        };
        take_centres(st);
        self.grid
            .resize(&st.x_ref[..ns], model.lx, model.lz, cut, max_layers);
        self.grid
            .sort(&st.x_ref[..ns], &mut self.perm, &mut self.counts);
        st.permute_small(&self.perm, &mut self.scratch);
        take_centres(st);
        self.build_lists_sorted(st, model, true);
    }

    /// Build the lists from `st.x_ref` without reordering (the order must already be the
    /// cell order of `x_ref`, as after a rebuild or a checkpoint restore).
    pub fn build_lists(&mut self, st: &State, model: &Model) {
        self.build_lists_sorted(st, model, false);
    }

    /// `build_lists`; `binned` says the grid already holds the cells of `x_ref` in storage
    /// order (right after the sort of a rebuild).
    fn build_lists_sorted(&mut self, st: &State, model: &Model, binned: bool) {
        let ns = st.n_small;
        if !binned {
            let (cut, max_layers) = self.cell_size(st, model);
            self.grid
                .resize(&st.x_ref[..ns], model.lx, model.lz, cut, max_layers);
            // cell_of in storage order (the order is the cell order already)
            self.grid
                .sort(&st.x_ref[..ns], &mut self.perm, &mut self.counts);
            debug_assert!(self.perm.iter().enumerate().all(|(k, &p)| k == p as usize));
        }
        // the glued and wall pairs first: their work counts in the block balance
        let n_glued = build_extra(&mut self.extra, &self.grid, st, model, self.skin);
        let n_wall_blocks = build_walls(
            &mut self.walls,
            st,
            model,
            self.skin,
            &self.extra,
            &mut self.large_partner,
        );
        let glued = &self.extra[..n_glued];
        let walls = &self.walls[..n_wall_blocks];
        self.ss.build(
            &self.grid,
            &st.x_ref[..ns],
            &st.radius[..ns],
            self.skin,
            model.lx,
            model.lz,
            self.block,
            self.history,
            &|work| large::add_block_work(glued, walls, st, model, work),
        );
        let bounds = &self.ss.block_start;
        large::by_block(glued, |e| e.a, bounds, &mut self.glued_start);
        large::by_block(walls, |p| p.a, bounds, &mut self.wall_start);
        debug_assert_eq!(self.glued_start.last(), Some(&(n_glued as u32)));
        debug_assert_eq!(self.wall_start.last(), Some(&(n_wall_blocks as u32)));
        self.extra_hist.clear();
        self.wall_hist.clear();
        if self.history {
            self.extra_hist.resize(self.extra.len(), DVec3::ZERO);
            self.wall_hist.resize(self.walls.len(), DVec3::ZERO);
        }
        crate::systems::integrate::plan(
            &self.ss.block_start,
            &self.ss.share_span,
            ns,
            st.n(),
            &mut self.finish_pieces,
            &mut self.finish_first,
            &mut self.finish_near,
            &mut self.span_tmp,
        );
        self.mark_near(st, model);
        self.common = DVec3::ZERO;
        let radius = &st.radius;
        let max_radius = |n: usize| {
            team::reduce(
                team::worth(n),
                n,
                0.0,
                |r| radius[r].iter().copied().fold(0.0, f64::max),
                f64::max,
            )
        };
        self.c_max = max_radius(st.n()) + max_radius(st.n_small);
        self.u_adv.resize(st.n(), 0.0);
        match &self.advect {
            Some(prof) => {
                let x_ref = &st.x_ref;
                team::for_each_mut(team::worth(st.n()), &mut self.u_adv, |a, u| {
                    *u = prof.at(x_ref[a].y)
                });
            }
            // no profile yet (first build, or a checkpoint without one): zeros keep the
            // rebuild test in bounds; `decide` then asks for a rebuild, which measures one
            None => self.u_adv.fill(0.0),
        }
        self.rebuilds += 1;
        self.last_build_step = st.step;
        self.built = true;
        self.precomputed = None;
    }

    /// Cell size (the largest small–small cutoff plus the skin) and the cap on the number of
    /// layers (four times the bed's layer count, plus 16).
    fn cell_size(&self, st: &State, model: &Model) -> (f64, usize) {
        let ns = st.n_small;
        let cut = (st.radius[..ns].iter().copied().fold(0.0, f64::max) * 2.0).max(model.d_ref)
            + self.skin;
        let cols = ((model.lx / cut) as usize).max(1) * ((model.lz / cut) as usize).max(1);
        (cut, 4 * ns / cols + 16)
    }

    /// The rebuild test's carried state (the lagged common displacement), for checkpoints.
    pub fn criterion_state(&self) -> DVec3 {
        self.common
    }

    fn mark_near(&mut self, st: &State, model: &Model) {
        let mut hi = f64::NEG_INFINITY;
        let mut lo = f64::INFINITY;
        for g in 0..st.glued.len() {
            hi = hi.max(st.glued.x[g].y + st.glued.radius[g]);
            lo = lo.min(st.glued.x[g].y - st.glued.radius[g]);
        }
        for w in &model.walls {
            if w.up {
                hi = hi.max(w.y);
                lo = f64::NEG_INFINITY;
            } else {
                lo = lo.min(w.y);
                hi = f64::INFINITY;
            }
        }
        let pad = self.margin + self.skin;
        self.near.resize(st.n(), false);
        team::for_each_mut(team::worth(st.n()), &mut self.near, |a, near| {
            let y = st.x_ref[a].y;
            let r = st.radius[a];
            *near = !(y - r > hi + pad || y + r < lo - pad);
        });
    }

    /// Whether the list must be rebuilt before the next force evaluation. Exact: no
    /// contact can be missed while this returns false.
    ///
    /// - `Displacement`: max |x − x_ref| > skin/2.
    /// - `MeanFlow`: max |x − x_ref − c| > skin/2 with c the previous step's mean
    ///   displacement (any common c bounds pair-distance changes by the skin), plus
    ///   |x − x_ref| > skin for particles near glued spheres or walls (which do not move), plus
    ///   a vertical travel above `margin` for the others (they could reach the base).
    /// - `Advected`: see [`crate::scene::schema::Rebuild::Advected`], with the same near and
    ///   margin rules.
    pub fn needs_rebuild(&mut self, st: &State, kind: Rebuild) -> bool {
        if let Some(r) = self.precomputed.take() {
            return r;
        }
        if !self.built {
            return true;
        }
        let t = self.elapsed(st.step);
        let mut acc = Accum::default();
        for a in 0..st.n() {
            self.accumulate(kind, a, st.kin[a].x - st.x_ref[a], t, &mut acc);
        }
        self.decide(kind, &acc, st.n(), t)
    }

    /// Time since the last build at step `step` [s].
    #[inline]
    pub fn elapsed(&self, step: u64) -> f64 {
        step.saturating_sub(self.last_build_step) as f64 * self.dt
    }

    /// Add particle `a` with displacement `d` = x − x_ref to the rebuild test.
    #[inline(always)]
    pub fn accumulate(&self, kind: Rebuild, a: usize, d: DVec3, t: f64, acc: &mut Accum) {
        self.rebuild_view().accumulate(kind, a, d, t, acc)
    }

    /// What the rebuild test reads per particle, borrowed apart from the rest of the lists.
    pub fn rebuild_view(&self) -> RebuildView<'_> {
        RebuildView {
            near: &self.near,
            u_adv: &self.u_adv,
            common: self.common,
        }
    }

    /// The per-particle inputs of the rebuild test taken out of the lists (for a pass that
    /// borrows the lists mutably meanwhile); [`Self::put_rebuild_inputs`] puts them back.
    pub fn take_rebuild_inputs(&mut self) -> RebuildInputs {
        RebuildInputs {
            near: std::mem::take(&mut self.near),
            u_adv: std::mem::take(&mut self.u_adv),
            common: self.common,
        }
    }

    pub fn put_rebuild_inputs(&mut self, r: RebuildInputs) {
        self.near = r.near;
        self.u_adv = r.u_adv;
    }

    /// The verdict of the rebuild test from the accumulated particles (updates the MeanFlow
    /// common displacement).
    pub fn decide(&mut self, kind: Rebuild, acc: &Accum, n: usize, t: f64) -> bool {
        if !self.built {
            return true;
        }
        let s = self.skin;
        match kind {
            Rebuild::Displacement => acc.m > 0.25 * s * s,
            Rebuild::MeanFlow => {
                self.common = acc.sum / n.max(1) as f64;
                acc.m > 0.25 * s * s || acc.near > s * s || acc.ydev > self.margin
            }
            Rebuild::Advected => {
                let Some(prof) = &self.advect else {
                    return true;
                };
                let shear = prof.g * t * (self.c_max + s);
                2.0 * acc.m.sqrt() + shear >= s || acc.near > s * s || acc.ydev > self.margin
            }
        }
    }

    /// Store the verdict computed by a fused integration pass for the next broadphase.
    pub fn set_precomputed(&mut self, rebuild: bool) {
        self.precomputed = Some(rebuild);
    }

    /// Every non-zero contact history as (owner id, partner key, ξ) — the state part of the
    /// lists, for checkpoints. Partner keys as in [`history_stash`].
    pub fn export_history(&mut self, st: &State) -> Vec<(u32, u32, DVec3)> {
        let mut out = Vec::new();
        if !self.history || !self.built {
            return out;
        }
        let ss = &self.ss;
        for i in 0..st.n_small {
            for p in ss.start[i] as usize..ss.start[i + 1] as usize {
                let h = ss.hist[p];
                if h != DVec3::ZERO {
                    out.push((st.id[i], st.id[(ss.nbr[p] & J_MASK) as usize], h));
                }
            }
        }
        for (e, &h) in self.extra.iter().zip(&self.extra_hist) {
            if h != DVec3::ZERO {
                let partner = if e.glued {
                    st.glued.id[e.b as usize]
                } else {
                    st.id[e.b as usize]
                };
                out.push((st.id[e.a as usize], partner, h));
            }
        }
        for (w, &h) in self.walls.iter().zip(&self.wall_hist) {
            if h != DVec3::ZERO {
                out.push((st.id[w.a as usize], WALL_KEY - w.wall, h));
            }
        }
        out
    }

    /// Rebuild the lists from `st.x_ref` exactly as they were, then put the exported
    /// histories back (checkpoint restore).
    #[allow(clippy::too_many_arguments)]
    pub fn restore(
        &mut self,
        st: &State,
        model: &Model,
        history: &[(u32, u32, DVec3)],
        rebuilds: u64,
        last_build_step: u64,
        common: DVec3,
        advect: Option<AdvectProfile>,
    ) {
        self.advect = advect;
        self.build_lists(st, model);
        self.common = common;
        self.stash.clear();
        for &(o, p, h) in history {
            self.stash.push(o, p, h);
        }
        self.restore_histories(st, true);
        self.rebuilds = rebuilds;
        self.last_build_step = last_build_step;
    }
}
