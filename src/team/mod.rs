//! The thread team of the step's parallel passes: the contact blocks and the end-of-step
//! pass run as `f(tid, n)` on `n` threads that stay awake between passes.
//!
//! Why not rayon's `par_iter` here: rayon's workers go to sleep a few microseconds after they
//! run out of work, and on this project's 2-vCPU KVM machine waking a sleeping vCPU costs
//! 40–110 µs per parallel region (measured: a 2-thread region after 36 µs of serial work took
//! 55–90 µs longer than ideal with rayon, 2–25 µs with this team). A chute25 step at two
//! threads is ~0.7 ms with two parallel regions, so rayon's wake-ups alone cost 15–30 % of
//! the step. The team's workers spin (then yield) for [`SPIN`] after each pass, like an
//! OpenMP runtime's `OMP_WAIT_POLICY=active` with a short block time, and only then sleep on
//! a condition variable; the long serial phases (list rebuilds, output) let them sleep.
//!
//! The split is static: thread `tid` of `n` takes [`share`]`(tid, n, items)`, so a thread
//! works on the same particles pass after pass (its cache keeps them). Results never depend
//! on `n`: every pass writes disjoint outputs per block or piece (fixed by the lists, not by
//! `n`) and reduces them in a fixed order.
//!
//! Every pass on the team is timed (two clock reads per part, ~50 ns a pass): each part's
//! busy time and the pass's wall time accumulate per driving thread until
//! [`drain_times`] moves them into the caller's [`PassTimes`] (the schedule does it per
//! system), for the thread timing table of `granlift bench` and `run` (like LAMMPS'
//! `min/avg/max time` and `%varavg` columns).
//!
//! One team per driving thread (thread-local), as large as `rayon::current_num_threads()`
//! there, so `--threads` (a rayon pool) sizes it and concurrent simulations in one process
//! (sweep jobs, tests) each have their own. A pass started from inside a pass runs all its
//! parts on the calling thread.
//!
//! The files: `workers.rs` (the team itself: its threads, a pass, the spin-then-sleep wait),
//! `times.rs` (the pass times), `items.rs` (a pass over items with work stealing), `slices.rs`
//! (per-element maps and order-free reductions over a thread's share), `shared.rs` (the
//! padded and shared-pointer helpers that the passes' workspace uses).

mod items;
mod shared;
mod slices;
mod times;
mod workers;

pub use items::run_items;
pub use shared::{Padded, SharedMut};
pub use slices::{for_each_mut, reduce};
pub use times::{PassTimes, drain_times};

use std::cell::{Cell, RefCell};
use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};
use workers::{Team, with_team};

/// How long an idle worker keeps polling for the next pass before it sleeps.
pub const SPIN: Duration = Duration::from_millis(2);
/// Pure spinning before the worker starts yielding its core between polls.
const SPIN_HOT: Duration = Duration::from_micros(100);

thread_local! {
    static TEAM: RefCell<Option<Team>> = const { RefCell::new(None) };
    static IN_PASS: Cell<bool> = const { Cell::new(false) };
    static TIMES: RefCell<PassTimes> = const { RefCell::new(PassTimes::new()) };
}

/// Threads a pass started here runs on.
pub fn threads() -> usize {
    rayon::current_num_threads().max(1)
}

/// Threads a pass started here runs on *concurrently*: [`threads`], or 1 inside a pass
/// (whose nested passes run their parts one after the other on the calling thread).
pub fn concurrent() -> usize {
    if IN_PASS.with(|p| p.get()) {
        1
    } else {
        threads()
    }
}

/// Wait until `count` reaches `n` (Acquire: what the other parts wrote before their Release
/// increments is visible after), spinning for [`SPIN_HOT`], then yielding the core: the
/// team's join, and inside a pass whose parts run concurrently ([`concurrent`]).
pub fn wait_for(count: &AtomicUsize, n: usize) {
    let t0 = Instant::now();
    while count.load(Ordering::Acquire) < n {
        if t0.elapsed() < SPIN_HOT {
            std::hint::spin_loop();
        } else {
            std::thread::yield_now();
        }
    }
}

/// Items (particles, list rows) from which a rebuild pass runs on the team rather than on
/// the calling thread: below it, waking the team costs more than the pass.
pub const PARALLEL_MIN: usize = 4096;

/// Whether a pass over `items` is worth running on the team: enough items and more than
/// one thread.
pub fn worth(items: usize) -> bool {
    items >= PARALLEL_MIN && threads() > 1
}

/// [`run`] when `parallel`, else `f(0, 1)` on the calling thread (a pass too small to be
/// worth waking the team).
pub fn run_if(parallel: bool, f: &(dyn Fn(usize, usize) + Sync)) {
    if parallel {
        run(f);
    } else {
        f(0, 1);
    }
}

/// Run `f(tid, n)` for `tid` in `0..n` (n = [`threads`]), concurrently, and return when all
/// have finished. A panic in any part is propagated after all parts ended.
pub fn run(f: &(dyn Fn(usize, usize) + Sync)) {
    let n = threads();
    if n == 1 || IN_PASS.with(|p| p.get()) {
        for tid in 0..n {
            f(tid, n);
        }
        return;
    }
    with_team(n, |team| team.run(f));
}

/// The contiguous share of `items` that thread `tid` of `n` takes.
#[inline]
pub fn share(tid: usize, n: usize, items: usize) -> Range<usize> {
    (tid * items / n)..((tid + 1) * items / n)
}

/// A rayon pool of `n` threads, for tests that run code on a team of that size.
#[cfg(test)]
pub fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
}

#[cfg(test)]
mod tests {
    use crate::team::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    #[test]
    fn every_part_runs_once_per_pass() {
        for n in [1, 2, 3] {
            pool(n).install(|| {
                let hits: Vec<AtomicU64> = (0..n).map(|_| AtomicU64::new(0)).collect();
                for _ in 0..1000 {
                    run(&|tid, m| {
                        assert_eq!(m, n);
                        hits[tid].fetch_add(1, Ordering::Relaxed);
                    });
                }
                assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1000));
            });
        }
    }

    #[test]
    fn shares_tile_the_items() {
        for n in 1..5 {
            for items in [0, 1, 2, 7, 100] {
                let mut next = 0;
                for tid in 0..n {
                    let r = share(tid, n, items);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, items);
            }
        }
    }

    #[test]
    fn a_nested_pass_runs_inline_and_a_panic_propagates() {
        pool(2).install(|| {
            let count = AtomicU64::new(0);
            run(&|_, _| {
                run(&|_, _| {
                    count.fetch_add(1, Ordering::Relaxed);
                })
            });
            assert_eq!(count.load(Ordering::Relaxed), 4);
            let r = std::panic::catch_unwind(|| run(&|tid, _| assert!(tid != 1, "part 1 fails")));
            assert!(r.is_err());
            // the team still works after a panic
            let count = AtomicU64::new(0);
            run(&|_, _| {
                count.fetch_add(1, Ordering::Relaxed);
            });
            assert_eq!(count.load(Ordering::Relaxed), 2);
        });
    }
}
