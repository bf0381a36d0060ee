//! The systems of the step (their order: the schedule, `src/sim/schedule/mod.rs`).

pub mod broadphase;
pub mod contact_pass;
pub mod gravity;
pub mod integrate;
pub mod prefetch;
pub mod tether;
pub mod watchdog;

/// Whether an O(n) per-particle pass is worth a parallel region: below this many particles
/// waking the worker threads costs more than the pass itself (the contact blocks are always
/// parallel). Results do not depend on it.
pub const PAR_MIN_PARTICLES: usize = 100_000;

/// Run per-particle passes on the thread team for `n` particles? (The team is the one
/// parallel layer inside the step; rayon only sizes it, `team::threads`.)
#[inline]
pub fn parallel_pass(n: usize) -> bool {
    n >= PAR_MIN_PARTICLES && crate::team::threads() > 1
}
