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
//! One team per driving thread (thread-local), as large as `rayon::current_num_threads()`
//! there, so `--threads` (a rayon pool) sizes it and concurrent simulations in one process
//! (sweep jobs, tests) each have their own. A pass started from inside a pass runs all its
//! parts on the calling thread.

use std::cell::{Cell, RefCell, UnsafeCell};
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// How long an idle worker keeps polling for the next pass before it sleeps.
pub const SPIN: Duration = Duration::from_millis(2);
/// Pure spinning before the worker starts yielding its core between polls.
const SPIN_HOT: Duration = Duration::from_micros(100);

type Job = *const (dyn Fn(usize, usize) + Sync + 'static);

struct Shared {
    n: usize,
    epoch: AtomicUsize,
    done: AtomicUsize,
    job: UnsafeCell<Option<Job>>,
    sleep: Mutex<()>,
    wake: Condvar,
    quit: AtomicBool,
    panicked: AtomicBool,
}

// SAFETY: `job` is written only by the driving thread while every worker waits for the next
// epoch (the previous pass has been joined), and read by workers only after they observe the
// new epoch (Release/Acquire on `epoch`).
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

/// `n` threads: the calling thread and `n − 1` workers.
struct Team {
    s: Arc<Shared>,
    workers: Vec<std::thread::JoinHandle<()>>,
}

thread_local! {
    static TEAM: RefCell<Option<Team>> = const { RefCell::new(None) };
    static IN_PASS: Cell<bool> = const { Cell::new(false) };
}

/// Threads a pass started here runs on.
pub fn threads() -> usize {
    rayon::current_num_threads().max(1)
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
    TEAM.with(|cell| {
        let mut slot = cell.borrow_mut();
        if slot.as_ref().is_none_or(|t| t.s.n != n) {
            *slot = None; // joins the old workers first
            *slot = Some(Team::new(n));
        }
        slot.as_ref().expect("team just made").run(f);
    });
}

/// The contiguous share of `items` that thread `tid` of `n` takes.
#[inline]
pub fn share(tid: usize, n: usize, items: usize) -> Range<usize> {
    (tid * items / n)..((tid + 1) * items / n)
}

impl Team {
    fn new(n: usize) -> Team {
        let s = Arc::new(Shared {
            n,
            epoch: AtomicUsize::new(0),
            done: AtomicUsize::new(0),
            job: UnsafeCell::new(None),
            sleep: Mutex::new(()),
            wake: Condvar::new(),
            quit: AtomicBool::new(false),
            panicked: AtomicBool::new(false),
        });
        let workers = (1..n)
            .map(|tid| {
                let s = Arc::clone(&s);
                std::thread::Builder::new()
                    .name(format!("granlift-team-{tid}"))
                    .spawn(move || worker(&s, tid))
                    .expect("cannot start a worker thread")
            })
            .collect();
        Team { s, workers }
    }

    fn run(&self, f: &(dyn Fn(usize, usize) + Sync)) {
        let s = &*self.s;
        // SAFETY: the lifetime is erased only while the pass runs: `Join` below waits (also
        // when `f(0, n)` unwinds) until every worker has finished its part, and workers never
        // touch the pointer after reporting done.
        let job: Job = unsafe {
            std::mem::transmute::<
                &(dyn Fn(usize, usize) + Sync),
                &'static (dyn Fn(usize, usize) + Sync + 'static),
            >(f)
        };
        // SAFETY: no worker reads `job` until the epoch below changes (see `Shared`).
        unsafe { *s.job.get() = Some(job) };
        s.done.store(0, Ordering::Relaxed);
        s.panicked.store(false, Ordering::Relaxed);
        s.epoch.fetch_add(1, Ordering::SeqCst);
        {
            let _g = s.sleep.lock().unwrap_or_else(|e| e.into_inner());
            s.wake.notify_all();
        }
        struct Join<'a>(&'a Shared);
        impl Drop for Join<'_> {
            fn drop(&mut self) {
                let t0 = Instant::now();
                while self.0.done.load(Ordering::Acquire) < self.0.n - 1 {
                    if t0.elapsed() < SPIN_HOT {
                        std::hint::spin_loop();
                    } else {
                        std::thread::yield_now();
                    }
                }
                IN_PASS.with(|p| p.set(false));
            }
        }
        IN_PASS.with(|p| p.set(true));
        let join = Join(s);
        f(0, s.n);
        drop(join);
        if s.panicked.swap(false, Ordering::Relaxed) {
            panic!("a worker thread of the step panicked (its message is above)");
        }
    }
}

fn worker(s: &Shared, tid: usize) {
    IN_PASS.with(|p| p.set(true));
    let mut seen = 0usize;
    loop {
        let t0 = Instant::now();
        let mut polls = 0u32;
        loop {
            let e = s.epoch.load(Ordering::Acquire);
            if e != seen {
                seen = e;
                break;
            }
            if s.quit.load(Ordering::Relaxed) {
                return;
            }
            polls = polls.wrapping_add(1);
            if !polls.is_multiple_of(64) {
                std::hint::spin_loop();
                continue;
            }
            let idle = t0.elapsed();
            if idle < SPIN_HOT {
                std::hint::spin_loop();
            } else if idle < SPIN {
                std::thread::yield_now();
            } else {
                let mut g = s.sleep.lock().unwrap_or_else(|e| e.into_inner());
                while s.epoch.load(Ordering::SeqCst) == seen && !s.quit.load(Ordering::SeqCst) {
                    g = s.wake.wait(g).unwrap_or_else(|e| e.into_inner());
                }
            }
        }
        // SAFETY: the epoch changed, so `job` holds this pass's closure, alive until we
        // report done (see `Team::run`).
        let job = unsafe { &*(*s.job.get()).expect("a pass without a job") };
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| job(tid, s.n)));
        if r.is_err() {
            s.panicked.store(true, Ordering::Relaxed);
        }
        s.done.fetch_add(1, Ordering::Release);
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        self.s.quit.store(true, Ordering::SeqCst);
        {
            let _g = self.s.sleep.lock().unwrap_or_else(|e| e.into_inner());
            self.s.wake.notify_all();
        }
        for h in self.workers.drain(..) {
            let _ = h.join();
        }
    }
}

/// A value alone on its cache lines (128 B: two lines, for the adjacent-line prefetcher), for
/// per-block or per-thread workspace that different threads write in one pass: without the
/// padding, `Vec` headers of neighbouring blocks share a line and every push of one thread
/// invalidates the other's.
#[derive(Debug, Default, Clone)]
#[repr(align(128))]
pub struct Padded<T>(pub T);

/// A raw pointer the parts of a pass share to write disjoint ranges of one slice.
pub struct SharedMut<T>(*mut T);
impl<T> Clone for SharedMut<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for SharedMut<T> {}
// SAFETY: only used through `slice`, whose callers guarantee disjoint ranges.
unsafe impl<T> Send for SharedMut<T> {}
unsafe impl<T> Sync for SharedMut<T> {}

impl<T> SharedMut<T> {
    pub fn new(s: &mut [T]) -> SharedMut<T> {
        SharedMut(s.as_mut_ptr())
    }

    /// # Safety
    /// `[a, b)` must be in bounds of the slice this was made from, that slice must outlive
    /// the result, and no other live slice may overlap `[a, b)`.
    #[inline]
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn slice<'a>(self, a: usize, b: usize) -> &'a mut [T] {
        unsafe { std::slice::from_raw_parts_mut(self.0.add(a), b - a) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU64;

    fn pool(n: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    }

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

    #[test]
    fn workers_wake_after_sleeping() {
        pool(2).install(|| {
            let count = AtomicU64::new(0);
            for _ in 0..3 {
                run(&|_, _| {
                    count.fetch_add(1, Ordering::Relaxed);
                });
                std::thread::sleep(SPIN * 3);
            }
            assert_eq!(count.load(Ordering::Relaxed), 6);
        });
    }
}
