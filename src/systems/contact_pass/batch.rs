//! The SIMD batch: up to [`LANES`] contacts in structure-of-arrays form, and the kernel run
//! over all its lanes at once. The lane loop calls the scalar [`pair_force`] with the same
//! IEEE operations per lane, so a batched contact has the bits of a scalar one.

use crate::contact::kernel::pair_force;
use crate::contact::params::PairParams;
use crate::contact::rolling::Rolling;
use crate::contact::traits::Law;
use glam::DVec3;

/// Contacts per batch: 16 lanes of f64 (two AVX-512 registers, four AVX2 ones).
pub(super) const LANES: usize = 16;

/// One batch of contacts in structure-of-arrays form.
#[derive(Clone, Copy)]
pub(super) struct Batch {
    pub n: usize,
    pub i: [u32; LANES],
    pub j: [u32; LANES],
    pub p: [u32; LANES],
    /// Whether the partner lies in another block.
    pub cross: [bool; LANES],
    pub rx: [f64; LANES],
    pub ry: [f64; LANES],
    pub rz: [f64; LANES],
    pub r2: [f64; LANES],
    pub rs: [f64; LANES],
    pub dvx: [f64; LANES],
    pub dvy: [f64; LANES],
    pub dvz: [f64; LANES],
    pub rwx: [f64; LANES],
    pub rwy: [f64; LANES],
    pub rwz: [f64; LANES],
    /// ω_i − ω_j, for rolling resistance only (else never read).
    pub dwx: [f64; LANES],
    pub dwy: [f64; LANES],
    pub dwz: [f64; LANES],
    pub hx: [f64; LANES],
    pub hy: [f64; LANES],
    pub hz: [f64; LANES],
    /// The rolling displacement ξ_r, for a rolling model with history only.
    pub rhx: [f64; LANES],
    pub rhy: [f64; LANES],
    pub rhz: [f64; LANES],
    /// Pair-type index into `Ctx::pair`.
    pub pt: [u32; LANES],
    pub fx: [f64; LANES],
    pub fy: [f64; LANES],
    pub fz: [f64; LANES],
    pub cx: [f64; LANES],
    pub cy: [f64; LANES],
    pub cz: [f64; LANES],
    /// Rolling torque on i, for rolling resistance only (else never written).
    pub trx: [f64; LANES],
    pub try_: [f64; LANES],
    pub trz: [f64; LANES],
}

impl Batch {
    pub(super) fn new() -> Self {
        let z = [0.0; LANES];
        Batch {
            n: 0,
            i: [0; LANES],
            j: [0; LANES],
            p: [0; LANES],
            cross: [false; LANES],
            rx: [1.0; LANES],
            ry: z,
            rz: z,
            r2: [1.0; LANES],
            rs: [2.0; LANES],
            dvx: z,
            dvy: z,
            dvz: z,
            rwx: z,
            rwy: z,
            rwz: z,
            dwx: z,
            dwy: z,
            dwz: z,
            hx: z,
            hy: z,
            hz: z,
            rhx: z,
            rhy: z,
            rhz: z,
            pt: [0; LANES],
            fx: z,
            fy: z,
            fz: z,
            cx: z,
            cy: z,
            cz: z,
            trx: z,
            try_: z,
            trz: z,
        }
    }
}

/// The kernel over all lanes of a batch (unused lanes hold harmless padding). Inlined into
/// the per-ISA block functions, where the lane loop vectorises.
#[inline(always)]
pub(super) fn kernel_lanes<L: Law, const UNIFORM: bool>(
    b: &mut Batch,
    pair: &[PairParams],
    dt: f64,
) {
    let p0 = pair[b.pt[0] as usize];
    for l in 0..LANES {
        let pp = if UNIFORM { p0 } else { pair[b.pt[l] as usize] };
        let r = DVec3::new(b.rx[l], b.ry[l], b.rz[l]);
        let dist = b.r2[l].sqrt();
        let delta = b.rs[l] - dist;
        let mut h = DVec3::new(b.hx[l], b.hy[l], b.hz[l]);
        let mut rh = if <L::R as Rolling>::HISTORY {
            DVec3::new(b.rhx[l], b.rhy[l], b.rhz[l])
        } else {
            DVec3::ZERO
        };
        let o = pair_force::<L>(
            &pp,
            r,
            dist,
            delta,
            DVec3::new(b.dvx[l], b.dvy[l], b.dvz[l]),
            DVec3::new(b.rwx[l], b.rwy[l], b.rwz[l]),
            if <L::R as Rolling>::ON {
                DVec3::new(b.dwx[l], b.dwy[l], b.dwz[l])
            } else {
                DVec3::ZERO
            },
            &mut h,
            &mut rh,
            dt,
        );
        b.fx[l] = o.f.x;
        b.fy[l] = o.f.y;
        b.fz[l] = o.f.z;
        b.cx[l] = o.c.x;
        b.cy[l] = o.c.y;
        b.cz[l] = o.c.z;
        b.hx[l] = h.x;
        b.hy[l] = h.y;
        b.hz[l] = h.z;
        if <L::R as Rolling>::HISTORY {
            b.rhx[l] = rh.x;
            b.rhy[l] = rh.y;
            b.rhz[l] = rh.z;
        }
        if <L::R as Rolling>::ON {
            b.trx[l] = o.tr.x;
            b.try_[l] = o.tr.y;
            b.trz[l] = o.tr.z;
        }
    }
}
