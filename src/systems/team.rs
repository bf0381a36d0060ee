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

use std::cell::{Cell, RefCell, UnsafeCell};
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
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
    /// Busy time of each worker's part in the last pass [ns] (index 0 unused: the driver
    /// times its own part).
    busy_ns: Vec<Padded<AtomicU64>>,
    /// Per thread, the items of a [`run_items`] pass it has not started: `next | end << 32`.
    queues: Vec<Padded<AtomicU64>>,
    /// Items taken from another thread's queue in the last [`run_items`] pass.
    stolen: AtomicU64,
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
    static TIMES: RefCell<PassTimes> = const { RefCell::new(PassTimes::new()) };
}

/// Time spent in the team's passes (only passes on two or more threads; a pass run inline
/// is not counted).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PassTimes {
    /// Passes counted.
    pub passes: u64,
    /// Wall time from the start of each pass to the end of its last part [s].
    pub wall: f64,
    /// Σ over passes of the slowest part's busy time [s]: the wall time the passes would
    /// take with no wake-up or join latency.
    pub critical: f64,
    /// Busy time of each thread's parts [s], by thread index.
    pub busy: Vec<f64>,
    /// Items of [`run_items`] passes done by a thread other than the one whose share they
    /// were in.
    pub stolen: u64,
}

impl PassTimes {
    pub const fn new() -> PassTimes {
        PassTimes {
            passes: 0,
            wall: 0.0,
            critical: 0.0,
            busy: Vec::new(),
            stolen: 0,
        }
    }

    /// Add `o` to these times.
    pub fn add(&mut self, o: &PassTimes) {
        self.passes += o.passes;
        self.wall += o.wall;
        self.critical += o.critical;
        self.stolen += o.stolen;
        if self.busy.len() < o.busy.len() {
            self.busy.resize(o.busy.len(), 0.0);
        }
        for (a, b) in self.busy.iter_mut().zip(&o.busy) {
            *a += b;
        }
    }

    pub fn clear(&mut self) {
        self.passes = 0;
        self.wall = 0.0;
        self.critical = 0.0;
        self.stolen = 0;
        self.busy.iter_mut().for_each(|b| *b = 0.0);
    }
}

/// Add the pass times this thread's passes accumulated since the last call to `into`, and
/// start counting afresh (no allocation once `into` has as many threads).
pub fn drain_times(into: &mut PassTimes) {
    TIMES.with(|t| {
        let mut t = t.borrow_mut();
        if t.passes > 0 {
            into.add(&t);
            t.clear();
        }
    });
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

/// The team of `n` threads of this driving thread (made, or remade for another `n`, here).
fn with_team(n: usize, f: impl FnOnce(&Team)) {
    TEAM.with(|cell| {
        let mut slot = cell.borrow_mut();
        if slot.as_ref().is_none_or(|t| t.s.n != n) {
            *slot = None; // joins the old workers first
            *slot = Some(Team::new(n));
        }
        f(slot.as_ref().expect("team just made"));
    });
}

/// Run `f(k)` once for every item `k` in `0..items` on the team, each item on one thread.
///
/// Thread `tid` starts with the contiguous share [`share`]`(tid, n, items)` and does it
/// from the front; a thread that has finished its own share takes the remaining items of
/// the others one at a time from the back of theirs (work stealing, like OpenMP's
/// `schedule(static)` with stealing). So with cores of equal speed every thread does the
/// items of a static split, pass after pass (its cache keeps them), and when one core runs
/// slow for a while (on a shared VM a vCPU can lose 20–30 % for seconds) the other takes
/// over the tail of its share instead of waiting for it. Which thread does an item never
/// changes a result as long as items write disjoint outputs.
pub fn run_items(items: usize, f: &(dyn Fn(usize) + Sync)) {
    let n = threads();
    if n == 1 || items <= 1 || IN_PASS.with(|p| p.get()) {
        for k in 0..items {
            f(k);
        }
        return;
    }
    assert!(items < u32::MAX as usize, "too many items for one pass");
    with_team(n, |team| {
        let s = &*team.s;
        for (tid, q) in s.queues.iter().enumerate() {
            let r = share(tid, n, items);
            // published to the workers by the epoch increment of `run` (SeqCst)
            q.0.store(pack(r.start, r.end), Ordering::Relaxed);
        }
        s.stolen.store(0, Ordering::Relaxed);
        team.run(&|tid, n| {
            while let Some(k) = take(&s.queues[tid].0, true) {
                f(k);
            }
            for d in 1..n {
                let q = &s.queues[(tid + d) % n].0;
                while let Some(k) = take(q, false) {
                    s.stolen.fetch_add(1, Ordering::Relaxed);
                    f(k);
                }
            }
        });
        let stolen = s.stolen.load(Ordering::Relaxed);
        TIMES.with(|t| t.borrow_mut().stolen += stolen);
    });
}

#[inline]
fn pack(next: usize, end: usize) -> u64 {
    next as u64 | (end as u64) << 32
}

/// Take the first (`front`) or the last item left in a queue, if any.
#[inline]
fn take(q: &AtomicU64, front: bool) -> Option<usize> {
    let mut cur = q.load(Ordering::Acquire);
    loop {
        let (next, end) = ((cur & 0xffff_ffff) as usize, (cur >> 32) as usize);
        if next >= end {
            return None;
        }
        let (new, k) = if front {
            (pack(next + 1, end), next)
        } else {
            (pack(next, end - 1), end - 1)
        };
        match q.compare_exchange_weak(cur, new, Ordering::AcqRel, Ordering::Acquire) {
            Ok(_) => return Some(k),
            Err(now) => cur = now,
        }
    }
}

/// `f(k, &mut v[k])` for every k: on the team when `parallel`, each thread over its share
/// of the slice. For per-element maps, whose result does not depend on the split.
pub fn for_each_mut<T: Send, F: Fn(usize, &mut T) + Sync>(parallel: bool, v: &mut [T], f: F) {
    let n = v.len();
    let p = SharedMut::new(v);
    run_if(parallel, &|tid, m| {
        let r = share(tid, m, n);
        // SAFETY: the threads' shares are disjoint ranges of v, which outlives the pass.
        let part = unsafe { p.slice(r.start, r.end) };
        for (k, x) in r.zip(part) {
            f(k, x);
        }
    });
}

/// `part` over each thread's share of `0..n` (on the team when `parallel`), the parts'
/// results combined with `merge` in the order they finish: only for reductions whose result
/// does not depend on that order or on the split (minima, maxima, counts).
pub fn reduce<T: Send, P: Fn(Range<usize>) -> T + Sync, M: Fn(T, T) -> T + Sync>(
    parallel: bool,
    n: usize,
    init: T,
    part: P,
    merge: M,
) -> T {
    let acc = std::sync::Mutex::new(Some(init));
    run_if(parallel, &|tid, m| {
        let r = part(share(tid, m, n));
        let mut a = acc.lock().unwrap_or_else(|e| e.into_inner());
        *a = a.take().map(|a| merge(a, r));
    });
    acc.into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .expect("every part merged")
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
            busy_ns: (0..n).map(|_| Padded(AtomicU64::new(0))).collect(),
            queues: (0..n).map(|_| Padded(AtomicU64::new(0))).collect(),
            stolen: AtomicU64::new(0),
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
        let t_pass = Instant::now();
        s.epoch.fetch_add(1, Ordering::SeqCst);
        {
            let _g = s.sleep.lock().unwrap_or_else(|e| e.into_inner());
            s.wake.notify_all();
        }
        struct Join<'a>(&'a Shared);
        impl Drop for Join<'_> {
            fn drop(&mut self) {
                wait_for(&self.0.done, self.0.n - 1);
                IN_PASS.with(|p| p.set(false));
            }
        }
        IN_PASS.with(|p| p.set(true));
        let join = Join(s);
        let t_own = Instant::now();
        f(0, s.n);
        let own = t_own.elapsed().as_secs_f64();
        drop(join);
        let wall = t_pass.elapsed().as_secs_f64();
        if s.panicked.swap(false, Ordering::Relaxed) {
            panic!("a worker thread of the step panicked (its message is above)");
        }
        TIMES.with(|t| {
            let mut t = t.borrow_mut();
            if t.busy.len() < s.n {
                t.busy.resize(s.n, 0.0);
            }
            t.passes += 1;
            t.wall += wall;
            t.busy[0] += own;
            let mut slowest = own;
            for tid in 1..s.n {
                // written before the worker's Release on `done`, which `Join` acquired
                let b = s.busy_ns[tid].0.load(Ordering::Relaxed) as f64 * 1e-9;
                t.busy[tid] += b;
                slowest = slowest.max(b);
            }
            t.critical += slowest;
        });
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
        let t_part = Instant::now();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| job(tid, s.n)));
        s.busy_ns[tid]
            .0
            .store(t_part.elapsed().as_nanos() as u64, Ordering::Relaxed);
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

    /// The first element's address.
    pub fn as_ptr(self) -> *mut T {
        self.0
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
    use super::*;
    use std::sync::atomic::AtomicU64;

    /// Every element is visited once, with its own index, on any team size (odd lengths
    /// too, whose shares differ by one).
    #[test]
    fn for_each_mut_visits_every_element_once_with_its_index() {
        for n in [1, 2, 3] {
            pool(n).install(|| {
                for len in [0, 1, 7, 10_001] {
                    let mut v = vec![0usize; len];
                    for_each_mut(true, &mut v, |k, x| *x += k + 1);
                    assert!(
                        v.iter().enumerate().all(|(k, &x)| x == k + 1),
                        "{n} threads, {len}"
                    );
                }
            });
        }
    }

    /// A maximum and a count over the team equal the serial ones, on any team size.
    #[test]
    fn reduce_gives_the_serial_maximum_and_count() {
        let v: Vec<f64> = (0..10_007).map(|k| ((k * 7919) % 10_007) as f64).collect();
        for n in [1, 2, 3] {
            pool(n).install(|| {
                let max = reduce(
                    true,
                    v.len(),
                    f64::NEG_INFINITY,
                    |r| v[r].iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    f64::max,
                );
                assert_eq!(max, 10_006.0);
                let count = reduce(true, v.len(), 0usize, |r| r.len(), |a, b| a + b);
                assert_eq!(count, v.len());
            });
        }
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
    fn every_item_runs_once_and_a_slow_thread_loses_its_tail() {
        for n in [1, 2, 3] {
            pool(n).install(|| {
                for items in [0, 1, 2, 5, 64] {
                    let hits: Vec<AtomicU64> = (0..items).map(|_| AtomicU64::new(0)).collect();
                    for _ in 0..50 {
                        run_items(items, &|k| {
                            hits[k].fetch_add(1, Ordering::Relaxed);
                        });
                    }
                    assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 50));
                }
            });
        }
        // thread 0 is slow on its own share: thread 1 takes items of it
        pool(2).install(|| {
            let mut t = PassTimes::default();
            drain_times(&mut t);
            let by: Vec<AtomicU64> = (0..16).map(|_| AtomicU64::new(9)).collect();
            run_items(16, &|k| {
                let on_worker = std::thread::current()
                    .name()
                    .is_some_and(|s| s.starts_with("granlift-team-"));
                by[k].store(on_worker as u64, Ordering::Relaxed);
                if !on_worker {
                    // 160 ms for thread 0's own share: the worker wakes long before
                    std::thread::sleep(Duration::from_millis(20));
                }
            });
            drain_times(&mut t);
            let did = |k: usize| by[k].load(Ordering::Relaxed);
            assert!((0..16).all(|k| did(k) <= 1), "an item did not run");
            let worker_took = (0..8).filter(|&k| did(k) == 1).count();
            let driver_took = (8..16).filter(|&k| did(k) == 0).count();
            assert!(worker_took > 0, "the idle thread stole nothing");
            assert_eq!(t.stolen as usize, worker_took + driver_took);
        });
    }

    #[test]
    fn pass_times_count_each_part_and_bound_the_wall() {
        pool(2).install(|| {
            let mut sink = PassTimes::default();
            drain_times(&mut sink);
            for _ in 0..5 {
                run(&|tid, _| {
                    // thread 1 works about 4 ms, thread 0 about 1 ms
                    std::thread::sleep(Duration::from_millis(if tid == 1 { 4 } else { 1 }));
                });
            }
            let mut t = PassTimes::default();
            drain_times(&mut t);
            assert_eq!(t.passes, 5);
            assert_eq!(t.busy.len(), 2);
            // sleeps last at least as long as asked; the slower part sets the critical path
            assert!(t.busy[0] >= 5e-3 && t.busy[1] >= 20e-3, "{t:?}");
            assert!(t.critical >= t.busy[1] && t.critical <= t.wall, "{t:?}");
            // drained: nothing left to take
            let mut again = PassTimes::default();
            drain_times(&mut again);
            assert_eq!(again, PassTimes::default());
        });
        // one thread: passes run inline and are not counted
        pool(1).install(|| {
            run(&|_, _| {});
            let mut t = PassTimes::default();
            drain_times(&mut t);
            assert_eq!(t.passes, 0);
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
