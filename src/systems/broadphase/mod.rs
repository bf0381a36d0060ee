//! Broadphase: the cell grid, the Verlet lists with a skin and periodic images, the rebuild
//! test, and the reordering of particles along the cell (Morton) order at every rebuild.
//! Contact histories survive rebuilds: the small–small ones follow their pairs by slot
//! through the re-sort ([`history_carry`]), the others (and all of them when the particles
//! change: insertion, checkpoint restore) go by particle id ([`history_stash`]).
//!
//! The lists are workspace: they are a deterministic function of the reference positions
//! `State::x_ref` (and the particle order at the build), so a checkpoint can rebuild them
//! exactly.
//!
//! The files: [`Lists`] here (the lists and their bookkeeping), `rebuild.rs` (a rebuild:
//! wrap, re-sort along the cell order, build the lists), `rebuild_test.rs` (whether the
//! lists must be rebuilt before the next force evaluation), `histories.rs` (the contact
//! histories across a rebuild and into a checkpoint), `advect.rs` (the mean-flow profile of
//! the Advected test), and the modules below.

mod advect;
pub mod cell_grid;
pub mod counting_sort;
mod histories;
pub mod history_carry;
pub mod history_stash;
pub mod large;
pub mod pair_list;
pub mod pieces;
mod rebuild;
mod rebuild_test;

pub use advect::{AdvectProfile, y_range};
pub use rebuild_test::{Accum, RebuildInputs, RebuildView};

use crate::scene::resolve::Model;
use crate::state::PermuteScratch;
use crate::team;
use cell_grid::CellGrid;
use glam::DVec3;
use history_stash::HistoryStash;
use large::{ExtraPair, WallPair};
use pair_list::{SsList, shift_table};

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
    /// spheres (by particle), then those of the large spheres ([`large::build_extra`]).
    pub extra: Vec<ExtraPair>,
    pub extra_hist: Vec<DVec3>,
    /// The rolling displacements ξ_r of a rolling model with history, one column per list
    /// beside ξ (`ss.hist`, `extra_hist`, `wall_hist`; empty without such a model).
    pub ss_rhist: Vec<DVec3>,
    pub extra_rhist: Vec<DVec3>,
    pub wall_rhist: Vec<DVec3>,
    /// Per force block (blocks + 1): where its particles' glued pairs start in `extra`; the
    /// last is where the large spheres' pairs start.
    pub glued_start: Vec<u32>,
    /// Particle–wall candidates: first those the force blocks evaluate, by particle, then
    /// the serial pass's ([`large::build_walls`]).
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
    /// Whether the law keeps a rolling history too (the `*_rhist` columns).
    pub roll_history: bool,
    /// Prefetch in the contact scan: `None` decides by the particles per thread
    /// ([`crate::systems::prefetch::wanted`]); results are the same either way.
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
    /// The rolling column's stash (empty without a rolling history).
    rstash: HistoryStash,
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
    /// made at each build (workspace, see `pieces::plan`).
    pub finish_pieces: Vec<(u32, u32)>,
    pub finish_first: Vec<u32>,
    /// Per piece: whether it is *near* (see `pieces::plan`).
    pub finish_near: Vec<bool>,
    /// Workspace of `pieces::plan`.
    span_tmp: Vec<(u32, u32)>,
}

impl Lists {
    pub fn new(model: &Model, history: bool) -> Lists {
        Lists {
            shifts: shift_table(model.lx, model.lz),
            skin: model.skin,
            block: model.block,
            history,
            roll_history: history && model.law.roll_history(),
            margin: 2.0 * model.d_ref,
            dt: model.dt,
            ..Default::default()
        }
    }

    /// Whether the contact scan over `n` particles prefetches its partners: the override
    /// [`Self::prefetch`], else by particles per thread
    /// ([`crate::systems::prefetch::wanted`]).
    pub fn prefetch_on(&self, n: usize) -> bool {
        self.prefetch
            .unwrap_or_else(|| crate::systems::prefetch::wanted(n))
    }

    /// Neighbour-list entries per mobile particle (half list, all kinds).
    pub fn entries_per_particle(&self, n: usize) -> f64 {
        (self.ss.n_pairs() + self.extra.len() + self.walls.len()) as f64 / n.max(1) as f64
    }
}
