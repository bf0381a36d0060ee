//! The batch's assembly: gather each recorded contact's geometry, relative motion and history
//! into the lanes, run the kernel, and scatter the forces and torques back in list order (so
//! the sums never depend on how contacts fall into batches). A partner in another block gets
//! its share recorded ([`CrossShare`]) instead of written.

use super::batch::{Batch, LANES, kernel_lanes};
use super::pass_data::{BlockOut, Ctx, SsRefs};
use super::work::PartnerKind;
use crate::contact::rolling::Rolling;
use crate::contact::traits::{Law, Tangential};
use crate::systems::broadphase::pair_list::{CrossShare, J_MASK};
use glam::DVec3;

/// Compute a batch and add its forces in contact order (the order of the list, whatever
/// the batching, so the sums do not depend on it).
///
/// The scan only records the list entry `p` and row `i` of each contact; the pair's geometry
/// is recomputed here, for contacts only.
#[inline(always)]
pub(super) fn flush<L: Law>(b: &mut Batch, c: &Ctx, ss: &SsRefs, o: &mut BlockOut) {
    let history = <L::T as Tangential>::HISTORY;
    let rolling = <L::R as Rolling>::ON;
    let roll_history = <L::R as Rolling>::HISTORY;
    for l in 0..b.n {
        let (i, p) = (b.i[l] as usize, b.p[l] as usize);
        // SAFETY: p is an entry of row i of this block's list and j one of its partners,
        // both checked when the list was built.
        unsafe {
            let e = *ss.nbr.get_unchecked(p);
            let j = (e & J_MASK) as usize;
            debug_assert!(j < c.kin.len() && i < c.kin.len());
            let (ki, kj) = (c.kin.get_unchecked(i), c.kin.get_unchecked(j));
            let r = ki.x - kj.x - *c.shifts.get_unchecked((e >> 28) as usize);
            let (ri, rj) = (c.radius_of(i), c.radius_of(j));
            let pm = *ss.start.get_unchecked(i) as usize + *ss.nin.get_unchecked(i) as usize;
            b.j[l] = j as u32;
            b.cross[l] = p >= pm;
            b.rx[l] = r.x;
            b.ry[l] = r.y;
            b.rz[l] = r.z;
            b.r2[l] = r.length_squared();
            b.rs[l] = ri + rj;
            let dv = ki.v - kj.v;
            let rw = ki.w * ri + kj.w * rj;
            b.dvx[l] = dv.x;
            b.dvy[l] = dv.y;
            b.dvz[l] = dv.z;
            b.rwx[l] = rw.x;
            b.rwy[l] = rw.y;
            b.rwz[l] = rw.z;
            if rolling {
                let dw = ki.w - kj.w;
                b.dwx[l] = dw.x;
                b.dwy[l] = dw.y;
                b.dwz[l] = dw.z;
            }
            if history {
                let h = *o.hist.get_unchecked(p - o.p0);
                b.hx[l] = h.x;
                b.hy[l] = h.y;
                b.hz[l] = h.z;
            }
            if roll_history {
                let h = *o.rhist.get_unchecked(p - o.p0);
                b.rhx[l] = h.x;
                b.rhy[l] = h.y;
                b.rhz[l] = h.z;
            }
            b.pt[l] = (*c.species.get_unchecked(i) as usize * c.ns
                + *c.species.get_unchecked(j) as usize) as u32;
        }
    }
    for l in b.n..LANES {
        b.pt[l] = b.pt[0];
    }
    if b.pt.iter().all(|&t| t == b.pt[0]) {
        kernel_lanes::<L, true>(b, c.pair, c.dt);
    } else {
        kernel_lanes::<L, false>(b, c.pair, c.dt);
    }
    // runs of the same i are summed in registers and added once
    let mut cur = b.i[0] as usize;
    let mut fi = DVec3::ZERO;
    let mut ti = DVec3::ZERO;
    for l in 0..b.n {
        let (i, j) = (b.i[l] as usize, b.j[l] as usize);
        let fo = DVec3::new(b.fx[l], b.fy[l], b.fz[l]);
        let co = DVec3::new(b.cx[l], b.cy[l], b.cz[l]);
        // SAFETY: i is in this block, j too for an in-block pair; p is this block's entry.
        unsafe {
            if i != cur {
                *o.rows.f.get_unchecked_mut(cur - o.rows.i0) += fi;
                *o.rows.t.get_unchecked_mut(cur - o.rows.i0) += ti;
                fi = DVec3::ZERO;
                ti = DVec3::ZERO;
                cur = i;
            }
            let (ri, rj) = (c.radius_of(i), c.radius_of(j));
            fi += fo;
            ti -= co * ri;
            // torque on j: −R_j c, and −τ_r with rolling resistance
            let mut tj = -(co * rj);
            if rolling {
                let tr = DVec3::new(b.trx[l], b.try_[l], b.trz[l]);
                ti += tr;
                tj -= tr;
            }
            if !b.cross[l] {
                debug_assert!(j >= o.rows.i0 && j - o.rows.i0 < o.rows.f.len());
                *o.rows.f.get_unchecked_mut(j - o.rows.i0) -= fo;
                if rolling {
                    *o.rows.t.get_unchecked_mut(j - o.rows.i0) += tj;
                } else {
                    *o.rows.t.get_unchecked_mut(j - o.rows.i0) -= co * rj;
                }
            } else {
                // within the capacity reserved at the build (one per cross entry)
                debug_assert!(o.shares.len() < o.shares.capacity());
                o.shares.push(CrossShare {
                    j: j as u32,
                    f: fo,
                    t: tj,
                });
            }
            if history {
                *o.hist.get_unchecked_mut(b.p[l] as usize - o.p0) =
                    DVec3::new(b.hx[l], b.hy[l], b.hz[l]);
            }
            if roll_history {
                *o.rhist.get_unchecked_mut(b.p[l] as usize - o.p0) =
                    DVec3::new(b.rhx[l], b.rhy[l], b.rhz[l]);
            }
            if c.diag {
                let r = DVec3::new(b.rx[l], b.ry[l], b.rz[l]);
                let delta = b.rs[l] - b.r2[l].sqrt();
                o.diag.note(
                    i as u32,
                    j as u32,
                    PartnerKind::Mobile,
                    delta / (2.0 * ri.min(rj)),
                    fo,
                    r,
                );
            }
        }
    }
    if b.n > 0 {
        o.rows.f[cur - o.rows.i0] += fi;
        o.rows.t[cur - o.rows.i0] += ti;
    }
    b.n = 0;
}
