//! The contact histories of the lists across a rebuild and into a checkpoint: stashed by
//! particle id before a build and put onto the new lists after it (the small–small rows
//! carry theirs by slot through the re-sort instead, [`super::history_carry`], unless the
//! particles changed), exported as (owner id, partner key, ξ) for a checkpoint and restored
//! from one (partner keys as in [`super::history_stash`]).

use super::history_stash::{self, WALL_KEY};
use super::pair_list::{J_MASK, SsList};
use super::{AdvectProfile, Lists, rows_threads};
use crate::scene::resolve::Model;
use crate::state::State;
use crate::systems::team::{self, SharedMut};
use glam::DVec3;

impl Lists {
    /// Stash every non-zero history by particle id (the small–small rows too when `rows`:
    /// in parallel, into one buffer per thread, concatenated in row order).
    pub(super) fn stash_histories(&mut self, st: &State, rows: bool) {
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
                row_histories(ss, st, i, |a, b, h| history_stash::push_pair(part, a, b, h));
            }
        };
        team::run_if(nt > 1, &collect);
        for part in &self.stash_parts[..nt] {
            self.stash.extend(part);
        }
        // moved out and back (no allocation) so that the lists can be read meanwhile
        let mut stash = std::mem::take(&mut self.stash);
        side_histories(self, st, |a, b, h, mobile| {
            if mobile {
                stash.push_pair(a, b, h)
            } else {
                stash.push(a, b, h)
            }
        });
        self.stash = stash;
    }

    /// Put stashed histories onto the new lists (onto the small–small rows too when `rows`).
    pub(super) fn restore_histories(&mut self, st: &State, rows: bool) {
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

    /// Every non-zero contact history as (owner id, partner key, ξ) — the state part of the
    /// lists, for checkpoints. Partner keys as in [`super::history_stash`].
    pub fn export_history(&mut self, st: &State) -> Vec<(u32, u32, DVec3)> {
        let mut out = Vec::new();
        if !self.history || !self.built {
            return out;
        }
        for i in 0..st.n_small {
            row_histories(&self.ss, st, i, |a, b, h| out.push((a, b, h)));
        }
        side_histories(self, st, |a, b, h, _| out.push((a, b, h)));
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

/// The non-zero histories of row `i` of the small–small list, in list order, as
/// f(owner id, partner id, ξ): what a stash and a checkpoint both read.
#[inline]
fn row_histories(ss: &SsList, st: &State, i: usize, mut f: impl FnMut(u32, u32, DVec3)) {
    for p in ss.start[i] as usize..ss.start[i + 1] as usize {
        let h = ss.hist[p];
        if h != DVec3::ZERO {
            f(st.id[i], st.id[(ss.nbr[p] & J_MASK) as usize], h);
        }
    }
}

/// The non-zero histories of the glued/large pairs, then of the wall pairs, in list order, as
/// f(owner id, partner key, ξ, both mobile) (partner keys as in [`super::history_stash`]).
fn side_histories(l: &Lists, st: &State, mut f: impl FnMut(u32, u32, DVec3, bool)) {
    for (e, &h) in l.extra.iter().zip(&l.extra_hist) {
        if h != DVec3::ZERO {
            if e.glued {
                f(st.id[e.a as usize], st.glued.id[e.b as usize], h, false);
            } else {
                f(st.id[e.a as usize], st.id[e.b as usize], h, true);
            }
        }
    }
    for (w, &h) in l.walls.iter().zip(&l.wall_hist) {
        if h != DVec3::ZERO {
            f(st.id[w.a as usize], WALL_KEY - w.wall, h, false);
        }
    }
}
