//! Software prefetch of the partners' data ahead of the contact scan, for scenes whose
//! particles no longer fit the core's cache.
//!
//! The scan reads x_j of every list entry and the flush v_j, ω_j, F_j, τ_j of every contact.
//! Along the Morton order most partners are near i in memory, but a pair that crosses a
//! boundary of a large Morton cube reaches far back or ahead; once the particle arrays
//! outgrow the L2 cache those reads miss, and the scan (whose next lane depends on the last
//! test) waits on them. Prefetching the partner's lines `DISTANCE` entries ahead (its x, v,
//! ω record, two lines, and its F and τ) hides that latency. Where the particles fit the
//! caches, the out-of-order core already overlaps the misses (they hit the L3) and the
//! prefetches are overhead, so the scan
//! prefetches only when the hot arrays (x, v, ω, F, τ: 120 B per particle) of one thread's
//! share of the particles exceed 4 L2 caches: 8 MiB here, from about 70k particles on one
//! thread and 140k on two ([`wanted`]). Measured with `granlift bench --ab-prefetch` (2 MiB L2
//! per core, chute scenes of `scenes/scaling/`; speed with /
//! without): one thread 16k 0.924, 64k 0.967, 1.062, 1.018 (three runs, the later two in a
//! slow spell), 96k 1.215, 128k 1.215, 256k 1.450, 1M 1.170; two threads 96k 1.015, 256k
//! 1.286, 1M 1.232.
//!
//! The same scan also asks for the lines of its own streams ahead: the ξ of the entry
//! `DISTANCE` ahead ([`history`]) and the row and neighbour words `DISTANCE + LIST_AHEAD`
//! ahead ([`entries`]), so that the neighbour word the partner prefetch loads is in cache.
//! The hardware prefetcher alone leaves those sequential streams short once they come from
//! memory. Measured in one process (ABBA windows of 10 steps, rebuild and diagnostic steps
//! not counted, one thread): ξ prefetch over partners only, +9 % at 1M, +12 % at 256k
//! (two threads +8 %, +18 %); the row and neighbour words on top, +7..9 % at 1M, ±0 at 256k;
//! all of it against no prefetch at all: the figures above. Also tried: radius and species of the partner (−2..−3 %),
//! the i-side x, v, ω, F, τ (+2.6 % at 1M, −6 % at 256k); both dropped.
//!
//! A prefetch never changes a result (no fault, no store): bits are the same either way.

use crate::state::Kin;
use glam::DVec3;
use std::sync::OnceLock;

/// List entries between the entry being scanned and the one whose partner is prefetched.
pub const DISTANCE: usize = 96;

/// List entries beyond [`DISTANCE`] whose row and neighbour words are prefetched (the scan
/// loads the neighbour word at `DISTANCE` to find the partner, so that load must hit).
pub const LIST_AHEAD: usize = 64;

/// Bytes per particle of the arrays the contact pass reads at random (x, v, ω, F, τ).
const HOT_BYTES: usize = 5 * 24;

/// The L2 cache of CPU 0 in bytes (sysfs), or 1 MiB where it cannot be read.
fn l2_bytes() -> usize {
    static L2: OnceLock<usize> = OnceLock::new();
    *L2.get_or_init(|| {
        std::fs::read_to_string("/sys/devices/system/cpu/cpu0/cache/index2/size")
            .ok()
            .and_then(|s| parse_size(s.trim()))
            .unwrap_or(1 << 20)
    })
}

/// "2048K", "2M", "1048576" → bytes.
fn parse_size(s: &str) -> Option<usize> {
    let (num, mul) = match s.as_bytes().last()? {
        b'K' | b'k' => (&s[..s.len() - 1], 1 << 10),
        b'M' | b'm' => (&s[..s.len() - 1], 1 << 20),
        b'G' | b'g' => (&s[..s.len() - 1], 1 << 30),
        _ => (s, 1),
    };
    num.parse::<usize>().ok().map(|n| n * mul)
}

/// Whether the scan over `n` particles, on the current number of threads, should prefetch
/// (a run's `Lists::prefetch`, set by `granlift bench --prefetch on|off`, overrides it).
pub fn wanted(n: usize) -> bool {
    worth_it(n, crate::team::threads(), l2_bytes())
}

/// The rule: one thread's share of the hot arrays exceeds 4 L2 caches.
fn worth_it(n: usize, threads: usize, l2: usize) -> bool {
    n * HOT_BYTES > 4 * l2 * threads.max(1)
}

/// Ask for the cache line holding byte `p` (never dereferenced).
#[inline(always)]
fn line_at(p: *const u8) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: prefetch is a hint; it neither faults nor reads the data into registers.
        unsafe { _mm_prefetch::<_MM_HINT_T0>(p as *const i8) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// Ask for the cache line holding `a[k]`. Any `k` is allowed: the address is computed with
/// wrapping arithmetic and never dereferenced.
#[inline(always)]
fn line<T>(a: &[T], k: usize) {
    line_at(a.as_ptr().wrapping_add(k) as *const u8);
}

/// Ask for the lines of particle j's x, v, ω (one 72 B record: two lines) and (offset `jf`
/// in the block's slices) F, τ.
#[inline(always)]
pub fn partner(kin: *const Kin, f: &[DVec3], t: &[DVec3], j: usize, jf: usize) {
    record(kin, j);
    line(f, jf);
    line(t, jf);
}

/// Ask for both lines of particle `k`'s x, v, ω record: those of its first and last byte
/// (72 B always span two lines). `k` may lie past the end.
#[inline(always)]
pub fn record(kin: *const Kin, k: usize) {
    let p = kin.wrapping_add(k) as *const u8;
    line_at(p);
    line_at(p.wrapping_add(std::mem::size_of::<Kin>() - 1));
}

/// Ask for the line of list entry `q`'s row (`owner`) and neighbour word (`nbr`); `q` may
/// lie past the ends.
#[inline(always)]
pub fn entries(owner: &[u32], nbr: &[u32], q: usize) {
    line(owner, q);
    line(nbr, q);
}

/// Ask for the line of the tangential history ξ of the block's entry `q` (the scan reads
/// and masks every entry's ξ).
#[inline(always)]
pub fn history(hist: &[DVec3], q: usize) {
    line(hist, q);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cache_sizes_parse_as_sysfs_writes_them() {
        assert_eq!(parse_size("2048K"), Some(2 << 20));
        assert_eq!(parse_size("1M"), Some(1 << 20));
        assert_eq!(parse_size("524288"), Some(524288));
        assert_eq!(parse_size("K"), None);
        assert_eq!(parse_size(""), None);
    }

    #[test]
    fn prefetch_only_where_a_threads_share_outgrows_four_l2_caches() {
        let l2 = 2 << 20;
        // 120 B per particle: 8 MiB per thread is 69,905 particles
        assert!(!worth_it(16_000, 1, l2) && !worth_it(64_000, 1, l2));
        assert!(worth_it(96_000, 1, l2) && !worth_it(96_000, 2, l2));
        assert!(worth_it(256_000, 2, l2) && worth_it(1_024_000, 2, l2));
        assert!(!worth_it(69_905, 1, l2) && worth_it(69_906, 1, l2));
    }
}
