//! The rebuild test: whether the lists must be rebuilt before the next force evaluation.
//! Exact: no contact can be missed while it says no. Per particle the displacement
//! d = x − x_ref is accumulated ([`Accum`]: maxima and, for MeanFlow, the sum) and the
//! verdict compares them with half the skin (see [`Lists::needs_rebuild`] for each
//! criterion); particles near glued spheres or walls ([`Lists`]' `near` flags, marked at
//! each build) are bounded by the skin in absolute terms too.

use super::Lists;
use crate::scene::resolve::Model;
use crate::scene::schema::Rebuild;
use crate::state::State;
use crate::team;
use glam::DVec3;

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

impl Lists {
    /// The rebuild test's carried state (the lagged common displacement), for checkpoints.
    pub fn criterion_state(&self) -> DVec3 {
        self.common
    }

    pub(super) fn mark_near(&mut self, st: &State, model: &Model) {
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
}
