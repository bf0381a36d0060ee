//! The pairs outside the small–small list: particles against glued spheres, pairs with a
//! large particle, and particles against walls. One pass for each kind, used both by a block
//! (its particles' glued and wall pairs, on its thread, after its sphere pairs) and by the
//! serial pass after the blocks (the large particles' pairs, then the remaining walls).
//!
//! Each pair goes through the same [`pair_force`] as the batched ones. The reactions on the
//! glued spheres and on each wall are sums of −F over the pairs in list order, continued from
//! the value passed in (+0 for a block, the blocks' sum for the serial pass), so the order of
//! summation is that of the list whoever runs the pass.

use super::pass_data::{Ctx, Rows};
use super::work::{Diag, PartnerKind};
use crate::contact::kernel::{PairOut, pair_force};
use crate::contact::params::PairParams;
use crate::contact::rolling::Rolling;
use crate::contact::traits::{Law, Tangential};
use crate::scene::resolve::WallSpec;
use crate::systems::broadphase::large::{ExtraPair, WallPair, wall_distance};
use glam::DVec3;

/// A pair outside the small–small list (branch vector `r`, radii summing to `rs`, relative
/// velocity `dv` and ω R sum `rw`): its force and overlap δ if the spheres overlap, else
/// `None` with the histories ξ and ξ_r reset.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn extra_pair<L: Law>(
    pp: &PairParams,
    r: DVec3,
    rs: f64,
    dv: DVec3,
    rw: DVec3,
    dw: DVec3,
    h: &mut DVec3,
    rh: &mut DVec3,
    dt: f64,
) -> Option<(PairOut, f64)> {
    let r2 = r.length_squared();
    if r2 >= rs * rs {
        *h = DVec3::ZERO;
        *rh = DVec3::ZERO;
        return None;
    }
    let dist = r2.sqrt();
    let delta = rs - dist;
    Some((
        pair_force::<L>(pp, r, dist, delta, dv, rw, dw, h, rh, dt),
        delta,
    ))
}

/// The sphere pairs `pairs` (with glued spheres, or between a large particle and another
/// mobile one) and their histories `hist` and `rhist` (empty for a law without): forces and
/// torques added to `rows` (which hold every particle `a`, and every mobile partner `b`),
/// −F on the glued spheres added to `reaction`, which is returned (see
/// [`crate::systems::broadphase::large::build_extra`] for why the sums keep their order).
pub(super) fn sphere_pairs<L: Law>(
    c: &Ctx,
    pairs: &[ExtraPair],
    hist: &mut [DVec3],
    rhist: &mut [DVec3],
    rows: &mut Rows,
    mut reaction: DVec3,
    diag: &mut Diag,
) -> DVec3 {
    let history = <L::T as Tangential>::HISTORY;
    let rolling = <L::R as Rolling>::ON;
    let roll_history = <L::R as Rolling>::HISTORY;
    let (mut dummy, mut rdummy) = (DVec3::ZERO, DVec3::ZERO);
    for (k, e) in pairs.iter().enumerate() {
        let (a, b) = (e.a as usize, e.b as usize);
        debug_assert!(a >= rows.i0 && a - rows.i0 < rows.f.len());
        let ka = c.kin.at(a);
        let ra = c.sp_radius[c.species[a] as usize];
        // a glued partner: ω_g = 0, v_g = 0; v − 0 is v exactly, and adding the zero ω_g R_g
        // turns a −0 component of ω R into +0, as it always did
        let (xb, vb, wb, rb) = if e.glued {
            (c.glued_x[b], DVec3::ZERO, DVec3::ZERO, c.glued_radius[b])
        } else {
            let kb = c.kin.at(b);
            (kb.x, kb.v, kb.w, c.sp_radius[c.species[b] as usize])
        };
        let r = ka.x - xb - c.shifts[e.code as usize];
        let rs = ra + rb;
        let h = if history { &mut hist[k] } else { &mut dummy };
        let rh = if roll_history {
            &mut rhist[k]
        } else {
            &mut rdummy
        };
        let pp = if e.glued {
            &c.pair_glued[e.pp as usize]
        } else {
            &c.pair[e.pp as usize]
        };
        let (dv, rw) = (ka.v - vb, ka.w * ra + wb * rb);
        let dw = ka.w - wb;
        let Some((out, delta)) = extra_pair::<L>(pp, r, rs, dv, rw, dw, h, rh, c.dt) else {
            continue;
        };
        rows.f[a - rows.i0] += out.f;
        rows.t[a - rows.i0] -= out.c * ra;
        if rolling {
            rows.t[a - rows.i0] += out.tr;
        }
        if e.glued {
            reaction -= out.f;
        } else {
            debug_assert!(b >= rows.i0 && b - rows.i0 < rows.f.len());
            rows.f[b - rows.i0] -= out.f;
            rows.t[b - rows.i0] -= out.c * rb;
            if rolling {
                rows.t[b - rows.i0] -= out.tr;
            }
        }
        if c.diag {
            let kind = if e.glued {
                PartnerKind::Glued
            } else {
                PartnerKind::Mobile
            };
            diag.note(e.a, e.b, kind, delta / (2.0 * ra.min(rb)), out.f, r);
        }
    }
    reaction
}

/// One particle–wall pair: particle `a` (radius `ra`, at height `y`, velocity `v`, ω R
/// `rw`, ω `w`) against `wall`, or `None` (history reset) when it does not touch. Returns the pair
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
    w: DVec3,
    h: &mut DVec3,
    rh: &mut DVec3,
    dt: f64,
) -> Option<(PairOut, f64, DVec3)> {
    let dist = wall_distance(wall, y);
    if dist >= ra || dist <= 0.0 {
        *h = DVec3::ZERO;
        *rh = DVec3::ZERO;
        return None;
    }
    let r = DVec3::new(0.0, y - wall.y, 0.0);
    let delta = ra - dist;
    Some((
        pair_force::<L>(pp, r, dist, delta, v, rw, w, h, rh, dt),
        delta,
        r,
    ))
}

/// Walls whose reaction the pass sums in locals (registers or its own stack) rather than in
/// the heap buffer `reaction`, which for a block may share a cache line with another block's.
const LOCAL_WALLS: usize = 4;

/// The wall pairs `pairs` and their histories `hist` and `rhist` (empty for a law without):
/// forces and torques added to `rows`, −F on each wall added to `reaction` (one per wall).
pub(super) fn wall_pairs<L: Law>(
    c: &Ctx,
    pairs: &[WallPair],
    hist: &mut [DVec3],
    rhist: &mut [DVec3],
    rows: &mut Rows,
    reaction: &mut [DVec3],
    diag: &mut Diag,
) {
    let history = <L::T as Tangential>::HISTORY;
    let rolling = <L::R as Rolling>::ON;
    let roll_history = <L::R as Rolling>::HISTORY;
    let (mut dummy, mut rdummy) = (DVec3::ZERO, DVec3::ZERO);
    // per wall: the sum continued from `reaction` in list order (either store)
    let mut local = [DVec3::ZERO; LOCAL_WALLS];
    for (l, r) in local.iter_mut().zip(reaction.iter()) {
        *l = *r;
    }
    for (k, wp) in pairs.iter().enumerate() {
        let a = wp.a as usize;
        debug_assert!(a >= rows.i0 && a - rows.i0 < rows.f.len());
        let sp = c.species[a] as usize;
        let ra = c.sp_radius[sp];
        let h = if history { &mut hist[k] } else { &mut dummy };
        let rh = if roll_history {
            &mut rhist[k]
        } else {
            &mut rdummy
        };
        let wall = &c.walls[wp.wall as usize];
        let pp = &c.wall_params[sp];
        let ka = c.kin.at(a);
        let Some((out, delta, r)) =
            wall_pair::<L>(pp, wall, ka.x.y, ra, ka.v, ka.w * ra, ka.w, h, rh, c.dt)
        else {
            continue;
        };
        rows.f[a - rows.i0] += out.f;
        rows.t[a - rows.i0] -= out.c * ra;
        if rolling {
            rows.t[a - rows.i0] += out.tr;
        }
        match local.get_mut(wp.wall as usize) {
            Some(r) => *r -= out.f,
            None => reaction[wp.wall as usize] -= out.f,
        }
        if c.diag {
            diag.note(
                wp.a,
                wp.wall,
                PartnerKind::Wall,
                delta / (2.0 * ra),
                out.f,
                r,
            );
        }
    }
    for (r, l) in reaction.iter_mut().zip(local) {
        *r = l;
    }
}
