//! The contact histories of the lists across a rebuild and into a checkpoint: stashed by
//! particle id before a build and put onto the new lists after it (the small–small rows
//! carry theirs by slot through the re-sort instead, [`super::history_carry`], unless the
//! particles changed), exported as (owner id, partner key, ξ) for a checkpoint and restored
//! from one (partner keys as in [`super::history_stash`]). The rolling displacements of a
//! rolling model with history are a second column (`ss_rhist`, `extra_rhist`, `wall_rhist`)
//! with its own stash, handled the same way except that they keep their sign when a pair is
//! seen from its other side (v_r is the same from both).

use super::history_stash::{self, WALL_KEY};
use super::pair_list::{J_MASK, SsList};
use super::{AdvectProfile, Lists, rows_threads};
use crate::scene::resolve::Model;
use crate::state::State;
use crate::team::{self, SharedMut};
use glam::DVec3;

impl Lists {
    /// Stash every non-zero history by particle id (the small–small rows too when `rows`:
    /// in parallel, into one buffer per thread, concatenated in row order).
    pub(super) fn stash_histories(&mut self, st: &State, rows: bool) {
        self.stash.clear();
        self.stash_roll(st, rows);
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
                row_histories(ss, &ss.hist, st, i, |a, b, h| {
                    history_stash::push_pair(part, a, b, h)
                });
            }
        };
        team::run_if(nt > 1, &collect);
        for part in &self.stash_parts[..nt] {
            self.stash.extend(part);
        }
        // moved out and back (no allocation) so that the lists can be read meanwhile
        let mut stash = std::mem::take(&mut self.stash);
        side_histories(
            self,
            &self.extra_hist,
            &self.wall_hist,
            st,
            |a, b, h, mobile| stash.push_keyed(a, b, h, mobile, true),
        );
        self.stash = stash;
    }

    /// The rolling column's part of [`Self::stash_histories`] (serial: only scenes with a
    /// rolling model with history have one).
    fn stash_roll(&mut self, st: &State, rows: bool) {
        self.rstash.clear();
        if !self.roll_history || !self.built {
            return;
        }
        let mut rs = std::mem::take(&mut self.rstash);
        let rows = if rows {
            st.n_small.min(self.ss.start.len().saturating_sub(1))
        } else {
            0
        };
        for i in 0..rows {
            row_histories(&self.ss, &self.ss_rhist, st, i, |a, b, h| {
                rs.push_keyed(a, b, h, true, false)
            });
        }
        side_histories(
            self,
            &self.extra_rhist,
            &self.wall_rhist,
            st,
            |a, b, h, mobile| rs.push_keyed(a, b, h, mobile, false),
        );
        self.rstash = rs;
    }

    /// Put stashed histories onto the new lists (onto the small–small rows too when `rows`).
    pub(super) fn restore_histories(&mut self, st: &State, rows: bool) {
        self.restore_xi(st, rows);
        self.restore_roll(st, rows);
    }

    /// The tangential column's part of [`Self::restore_histories`].
    fn restore_xi(&mut self, st: &State, rows: bool) {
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
        if rows {
            let ss = &mut self.ss;
            rows_lookup(&self.stash, &ss.start, &ss.nbr, &mut ss.hist, st);
        }
        side_lookup(
            &self.stash,
            &self.extra,
            &self.walls,
            &mut self.extra_hist,
            &mut self.wall_hist,
            st,
        );
    }

    /// The rolling column's part of [`Self::restore_histories`].
    fn restore_roll(&mut self, st: &State, rows: bool) {
        let n = usize::from(self.roll_history);
        self.extra_rhist.clear();
        self.wall_rhist.clear();
        self.extra_rhist.resize(n * self.extra.len(), DVec3::ZERO);
        self.wall_rhist.resize(n * self.walls.len(), DVec3::ZERO);
        if !self.roll_history || self.rstash.is_empty() {
            return;
        }
        self.rstash.finish(st.slot_of_id.len());
        if rows {
            rows_lookup(
                &self.rstash,
                &self.ss.start,
                &self.ss.nbr,
                &mut self.ss_rhist,
                st,
            );
        }
        side_lookup(
            &self.rstash,
            &self.extra,
            &self.walls,
            &mut self.extra_rhist,
            &mut self.wall_rhist,
            st,
        );
    }

    /// Every non-zero contact history as (owner id, partner key, ξ) — the state part of the
    /// lists, for checkpoints. Partner keys as in [`super::history_stash`].
    pub fn export_history(&mut self, st: &State) -> Vec<(u32, u32, DVec3)> {
        let mut out = Vec::new();
        if !self.history || !self.built {
            return out;
        }
        for i in 0..st.n_small {
            row_histories(&self.ss, &self.ss.hist, st, i, |a, b, h| {
                out.push((a, b, h))
            });
        }
        side_histories(self, &self.extra_hist, &self.wall_hist, st, |a, b, h, _| {
            out.push((a, b, h))
        });
        out
    }

    /// Every non-zero rolling displacement as (owner id, partner key, ξ_r), for checkpoints
    /// (empty unless the law keeps one).
    pub fn export_roll_history(&mut self, st: &State) -> Vec<(u32, u32, DVec3)> {
        let mut out = Vec::new();
        if !self.roll_history || !self.built {
            return out;
        }
        for i in 0..st.n_small {
            row_histories(&self.ss, &self.ss_rhist, st, i, |a, b, h| {
                out.push((a, b, h))
            });
        }
        side_histories(
            self,
            &self.extra_rhist,
            &self.wall_rhist,
            st,
            |a, b, h, _| out.push((a, b, h)),
        );
        out
    }

    /// Rebuild the lists from `st.x_ref` exactly as they were, then put the exported
    /// histories (ξ, and ξ_r in `roll`) back (checkpoint restore).
    #[allow(clippy::too_many_arguments)]
    pub fn restore(
        &mut self,
        st: &State,
        model: &Model,
        history: &[(u32, u32, DVec3)],
        roll: &[(u32, u32, DVec3)],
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
        self.rstash.clear();
        for &(o, p, h) in roll {
            self.rstash.push(o, p, h);
        }
        self.restore_histories(st, true);
        self.rebuilds = rebuilds;
        self.last_build_step = last_build_step;
    }
}

/// The non-zero histories of row `i` of the small–small list in the column `col` (ξ or
/// ξ_r), in list order, as f(owner id, partner id, value): what a stash and a checkpoint
/// both read.
#[inline]
fn row_histories(
    ss: &SsList,
    col: &[DVec3],
    st: &State,
    i: usize,
    mut f: impl FnMut(u32, u32, DVec3),
) {
    for p in ss.start[i] as usize..ss.start[i + 1] as usize {
        let h = col[p];
        if h != DVec3::ZERO {
            f(st.id[i], st.id[(ss.nbr[p] & J_MASK) as usize], h);
        }
    }
}

/// The non-zero histories of the glued/large pairs (column `extra`), then of the wall pairs
/// (`walls`), in list order, as f(owner id, partner key, value, both mobile) (partner keys as
/// in [`super::history_stash`]).
fn side_histories(
    l: &Lists,
    extra: &[DVec3],
    walls: &[DVec3],
    st: &State,
    mut f: impl FnMut(u32, u32, DVec3, bool),
) {
    for (e, &h) in l.extra.iter().zip(extra) {
        if h != DVec3::ZERO {
            if e.glued {
                f(st.id[e.a as usize], st.glued.id[e.b as usize], h, false);
            } else {
                f(st.id[e.a as usize], st.id[e.b as usize], h, true);
            }
        }
    }
    for (w, &h) in l.walls.iter().zip(walls) {
        if h != DVec3::ZERO {
            f(st.id[w.a as usize], WALL_KEY - w.wall, h, false);
        }
    }
}

/// Look the glued/large pairs' and the wall pairs' histories up in `stash` (finished) into
/// the columns `extra_col` and `wall_col` (sized to the pairs).
fn side_lookup(
    stash: &history_stash::HistoryStash,
    extra: &[super::large::ExtraPair],
    walls: &[super::large::WallPair],
    extra_col: &mut [DVec3],
    wall_col: &mut [DVec3],
    st: &State,
) {
    for (e, h) in extra.iter().zip(extra_col.iter_mut()) {
        let partner = if e.glued {
            st.glued.id[e.b as usize]
        } else {
            st.id[e.b as usize]
        };
        *h = stash.get(st.id[e.a as usize], partner);
    }
    for (w, h) in walls.iter().zip(wall_col.iter_mut()) {
        *h = stash.get(st.id[w.a as usize], WALL_KEY - w.wall);
    }
}

/// Look the small–small rows' (`start`, `nbr`) histories up in `stash` (finished) into the
/// column `col` (one entry per list entry), on the step's team when it is worth it.
fn rows_lookup(
    stash: &history_stash::HistoryStash,
    start: &[u32],
    nbr: &[u32],
    col: &mut [DVec3],
    st: &State,
) {
    assert_eq!(col.len(), nbr.len());
    let hp = SharedMut::new(col);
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
    team::run_if(team::worth(ns), &look);
}
