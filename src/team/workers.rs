//! The team itself: `n` threads, the calling one and `n − 1` workers, made per driving
//! thread. A pass publishes its closure and bumps the epoch; each worker runs its part,
//! reports done (Release) and polls for the next epoch: spinning, then yielding, for
//! [`SPIN`], then sleeping on a condition variable. A panic in a part is caught, the join
//! waits for every part, and the driver panics after. The pass times of every part are
//! accumulated per driving thread ([`super::times`]).

use super::{IN_PASS, Padded, SPIN, SPIN_HOT, TEAM, TIMES, wait_for};
use std::cell::UnsafeCell;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Instant;

type Job = *const (dyn Fn(usize, usize) + Sync + 'static);

pub(super) struct Shared {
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
    pub(super) queues: Vec<Padded<AtomicU64>>,
    /// Items taken from another thread's queue in the last [`run_items`] pass.
    pub(super) stolen: AtomicU64,
}

// SAFETY: `job` is written only by the driving thread while every worker waits for the next
// epoch (the previous pass has been joined), and read by workers only after they observe the
// new epoch (Release/Acquire on `epoch`).
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

/// `n` threads: the calling thread and `n − 1` workers.
pub(super) struct Team {
    pub(super) s: Arc<Shared>,
    workers: Vec<std::thread::JoinHandle<()>>,
}

/// The team of `n` threads of this driving thread (made, or remade for another `n`, here).
pub(super) fn with_team(n: usize, f: impl FnOnce(&Team)) {
    TEAM.with(|cell| {
        let mut slot = cell.borrow_mut();
        if slot.as_ref().is_none_or(|t| t.s.n != n) {
            *slot = None; // joins the old workers first
            *slot = Some(Team::new(n));
        }
        f(slot.as_ref().expect("team just made"));
    });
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

    pub(super) fn run(&self, f: &(dyn Fn(usize, usize) + Sync)) {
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

#[cfg(test)]
mod tests {
    use crate::team::*;
    use std::sync::atomic::{AtomicU64, Ordering};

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
