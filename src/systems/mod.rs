//! The systems of the step (their order: the schedule, `src/schedule/mod.rs`).

pub mod broadphase;
pub mod contact;
pub mod fused_end;
pub mod gravity;
pub mod integrate;
pub mod team;
pub mod tether;
pub mod watchdog;

/// Whether an O(n) per-particle pass is worth a parallel region: below this many particles
/// waking the worker threads costs more than the pass itself (the contact blocks are always
/// parallel). Results do not depend on it.
pub const PAR_MIN_PARTICLES: usize = 100_000;

/// Run per-particle passes in parallel for `n` particles?
#[inline]
pub fn parallel_pass(n: usize) -> bool {
    n >= PAR_MIN_PARTICLES && rayon::current_num_threads() > 1
}
