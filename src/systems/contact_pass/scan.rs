//! The candidate scan of one small–small block: every list entry of the block's rows is
//! tested for overlap, branch-free; contacts go into the SIMD batch
//! ([`super::batch_assembly::flush`]), open pairs get their history cleared. Compiled once per
//! instruction set (AVX-512, AVX2, baseline), chosen at run time; all give the same bits.

use super::batch::{Batch, LANES};
use super::batch_assembly::flush;
use super::pass_data::{BlockOut, Ctx, SsRefs};
use crate::contact::rolling::Rolling;
use crate::contact::traits::{Law, Tangential};
use crate::systems::broadphase::pair_list::J_MASK;
use crate::systems::prefetch;
use glam::DVec3;

/// Evaluate one small–small block: slots `[i0, i1)`.
///
/// The scan is branch-free: every entry's index is written into the next free lane, which
/// only advances for a contact, and an open pair's history is masked to zero (a contact's is
/// read and rewritten by the flush, which comes later).
#[inline(always)]
fn small_block_impl<L: Law>(c: &Ctx, ss: &SsRefs, i0: usize, i1: usize, o: &mut BlockOut) {
    let history = <L::T as Tangential>::HISTORY;
    let roll_history = <L::R as Rolling>::HISTORY;
    let mut b = Batch::new();
    o.shares.clear();
    assert!(
        ss.start[i1] as usize <= ss.nbr.len()
            && i1 <= c.kin.len()
            && o.hist.len()
                >= if history {
                    ss.start[i1] as usize - o.p0
                } else {
                    0
                }
    );
    let (pa, pb) = (ss.start[i0] as usize, ss.start[i1] as usize);
    assert!(ss.owner.len() >= pb);
    for p in pa..pb {
        // SAFETY: p < start[i1] ≤ nbr.len() = owner.len() (asserted above); i = owner[p] is
        // in [i0, i1) and j and the image code were checked when the list was built; hist
        // covers this block's entries.
        let touching = unsafe {
            if c.prefetch {
                let q = (p + prefetch::DISTANCE).min(pb - 1);
                let jq = (*ss.nbr.get_unchecked(q) & J_MASK) as usize;
                prefetch::partner(
                    c.kin.as_ptr(),
                    o.rows.f,
                    o.rows.t,
                    jq,
                    jq.wrapping_sub(o.rows.i0),
                );
                prefetch::entries(ss.owner, ss.nbr, q + prefetch::LIST_AHEAD);
                if history {
                    prefetch::history(o.hist, q - o.p0);
                }
            }
            let i = *ss.owner.get_unchecked(p) as usize;
            debug_assert!(i >= i0 && i < i1);
            let xi = c.kin.get_unchecked(i).x;
            let ri = c.radius_of(i);
            let e = *ss.nbr.get_unchecked(p);
            let j = (e & J_MASK) as usize;
            debug_assert!(j < c.kin.len());
            let r = xi - c.kin.get_unchecked(j).x - *c.shifts.get_unchecked((e >> 28) as usize);
            let rs = ri + c.radius_of(j);
            let touching = r.length_squared() < rs * rs;
            if history {
                let h = o.hist.get_unchecked_mut(p - o.p0);
                // opaque: a mask LLVM can see is 0 or all ones turns this store into a
                // masked store (`vmaskmovpd` on AVX2), microcoded and slow on AMD Zen
                let keep = opaque_mask((touching as u64).wrapping_neg());
                *h = DVec3::new(
                    f64::from_bits(h.x.to_bits() & keep),
                    f64::from_bits(h.y.to_bits() & keep),
                    f64::from_bits(h.z.to_bits() & keep),
                );
                if roll_history {
                    // the rolling displacement ends with the contact too
                    let rh = o.rhist.get_unchecked_mut(p - o.p0);
                    *rh = DVec3::new(
                        f64::from_bits(rh.x.to_bits() & keep),
                        f64::from_bits(rh.y.to_bits() & keep),
                        f64::from_bits(rh.z.to_bits() & keep),
                    );
                }
            }
            *b.p.get_unchecked_mut(b.n) = p as u32;
            *b.i.get_unchecked_mut(b.n) = i as u32;
            touching
        };
        b.n += touching as usize;
        if b.n == LANES {
            flush::<L>(&mut b, c, ss, o);
        }
    }
    if b.n > 0 {
        flush::<L>(&mut b, c, ss, o);
    }
}

/// `m` unchanged, but hidden from the optimiser (an empty `asm!` block, no instruction).
///
/// The scan masks each open pair's history with `ξ & m` (m = 0 or all ones) and stores it
/// back. Knowing m is one of the two, LLVM rewrites that into a store of ξ's x, y under a mask
/// (`vmaskmovpd` in the AVX2 build): a microcoded instruction on AMD Zen, slower there than no
/// SIMD at all (the measurement is in `docs/architecture-contact.md`). With m opaque the store
/// is a plain one; the stored bits are the same.
#[inline(always)]
fn opaque_mask(m: u64) -> u64 {
    #[allow(unused_mut)]
    let mut m = m;
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the block is empty: it reads and writes no memory and changes no flag; it only
    // keeps the compiler from reasoning about m's value.
    unsafe {
        std::arch::asm!("/* {0} */", inout(reg) m, options(pure, nomem, nostack, preserves_flags));
    }
    m
}

/// The block loop compiled for AVX-512.
///
/// # Safety
/// The CPU must support AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn small_block_avx512<L: Law>(c: &Ctx, ss: &SsRefs, i0: usize, i1: usize, o: &mut BlockOut) {
    small_block_impl::<L>(c, ss, i0, i1, o)
}

/// The block loop compiled for AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn small_block_avx2<L: Law>(c: &Ctx, ss: &SsRefs, i0: usize, i1: usize, o: &mut BlockOut) {
    small_block_impl::<L>(c, ss, i0, i1, o)
}

/// The contact kernel this process runs, as [`simd_level`] chooses it at run time: `avx512f`,
/// `avx2` or `scalar` (no SIMD extension, or `bench --kernel scalar`). Recorded in every
/// output's provenance.
pub fn simd_path() -> &'static str {
    match simd_level() {
        2 => "avx512f",
        1 => "avx2",
        _ => "scalar",
    }
}

/// `granlift bench --kernel scalar`: the baseline kernel for the rest of the process (a
/// measurement switch; every kernel gives the same bits).
static SCALAR_ONLY: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Run the baseline (scalar) kernel from now on, whatever the CPU offers.
pub fn force_scalar_kernel() {
    SCALAR_ONLY.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// SIMD level of the kernel: 2 AVX-512, 1 AVX2, 0 baseline (the CPU's widest, unless
/// [`force_scalar_kernel`] was called).
pub(super) fn simd_level() -> u8 {
    use std::sync::OnceLock;
    static LEVEL: OnceLock<u8> = OnceLock::new();
    if SCALAR_ONLY.load(std::sync::atomic::Ordering::Relaxed) {
        return 0;
    }
    *LEVEL.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return 2;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return 1;
            }
        }
        0
    })
}

/// Evaluate one block with the widest kernel this CPU has (all give the same bits).
pub(super) fn small_block<L: Law>(c: &Ctx, ss: &SsRefs, i0: usize, i1: usize, o: &mut BlockOut) {
    match simd_level() {
        // SAFETY: the level was detected at run time.
        #[cfg(target_arch = "x86_64")]
        2 => unsafe { small_block_avx512::<L>(c, ss, i0, i1, o) },
        #[cfg(target_arch = "x86_64")]
        1 => unsafe { small_block_avx2::<L>(c, ss, i0, i1, o) },
        _ => small_block_impl::<L>(c, ss, i0, i1, o),
    }
}

#[cfg(test)]
mod tests {
    use super::opaque_mask;

    #[test]
    fn the_opaque_mask_passes_every_bit_through() {
        for m in [0, u64::MAX, 1, 1 << 63, 0x0123_4567_89ab_cdef] {
            assert_eq!(opaque_mask(std::hint::black_box(m)), m);
        }
        // as the scan uses it on a history component: all ones keeps it, zero clears it
        let h = -1.25e-7_f64;
        let keep = |t: bool| opaque_mask((t as u64).wrapping_neg());
        assert_eq!(
            f64::from_bits(h.to_bits() & keep(true)).to_bits(),
            h.to_bits()
        );
        assert_eq!(f64::from_bits(h.to_bits() & keep(false)).to_bits(), 0);
    }
}
