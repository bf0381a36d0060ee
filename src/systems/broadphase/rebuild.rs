//! A rebuild of the lists: wrap the positions into the box, re-sort the particles along the
//! cell (Morton) order, build the small–small half Verlet list with its skin and periodic
//! image codes, the glued, large-sphere and wall pairs, and carry the contact histories
//! over. The lists are a deterministic function of the reference positions `x_ref` and the
//! particle order at the build, so a checkpoint can rebuild them exactly.

use super::large::{build_extra, build_walls};
use super::{AdvectProfile, Lists, history_carry, large};
use crate::scene::resolve::Model;
use crate::state::State;
use crate::team;
use glam::DVec3;

impl Lists {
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
            std::mem::swap(&mut self.ss_rhist, &mut self.prev.rhist);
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
                &mut self.ss_rhist,
                team::worth(ns),
            );
        }
        self.restore_histories(st, !by_slot);
    }

    /// Rebuild from the current positions (any order) with the given exported histories
    /// (owner id, partner key, ξ), e.g. after particles were added or moved (no rolling
    /// displacements: [`Self::rebuild_with_histories`]).
    pub fn rebuild_with_history(
        &mut self,
        st: &mut State,
        model: &Model,
        history: &[(u32, u32, DVec3)],
    ) {
        self.rebuild_with_histories(st, model, history, &[]);
    }

    /// [`Self::rebuild_with_history`] with the rolling displacements ξ_r (`roll`, same
    /// keys) too.
    pub fn rebuild_with_histories(
        &mut self,
        st: &mut State,
        model: &Model,
        history: &[(u32, u32, DVec3)],
        roll: &[(u32, u32, DVec3)],
    ) {
        st.wrap_centres(model.lx, model.lz);
        self.build_from_current(st, model);
        self.stash.clear();
        self.rstash.clear();
        if self.history {
            let n_mobile_ids = st.slot_of_id.len() as u32;
            let mobile = |p: u32| p < n_mobile_ids && st.slot_of_id[p as usize] != u32::MAX;
            // mobile partners are looked up from either side
            for &(o, p, h) in history {
                self.stash.push_keyed(o, p, h, mobile(p), true);
            }
            for &(o, p, h) in roll.iter().filter(|_| self.roll_history) {
                self.rstash.push_keyed(o, p, h, mobile(p), false);
            }
        }
        self.restore_histories(st, true);
    }

    /// Build the lists taking the current positions as reference (positions already wrapped):
    /// sorts the small particles by cell. Histories are cleared.
    pub(super) fn build_from_current(&mut self, st: &mut State, model: &Model) {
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
    pub(super) fn build_lists_sorted(&mut self, st: &State, model: &Model, binned: bool) {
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
        // the rolling column, zeros (the small–small one as long as ξ's)
        let nr = usize::from(self.roll_history);
        for (col, len) in [
            (&mut self.ss_rhist, self.ss.hist.len()),
            (&mut self.extra_rhist, self.extra.len()),
            (&mut self.wall_rhist, self.walls.len()),
        ] {
            col.clear();
            col.resize(nr * len, DVec3::ZERO);
        }
        super::pieces::plan(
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
    pub(super) fn cell_size(&self, st: &State, model: &Model) -> (f64, usize) {
        let ns = st.n_small;
        let cut = (st.radius[..ns].iter().copied().fold(0.0, f64::max) * 2.0).max(model.d_ref)
            + self.skin;
        let cols = ((model.lx / cut) as usize).max(1) * ((model.lz / cut) as usize).max(1);
        (cut, 4 * ns / cols + 16)
    }
}
