//! A pass over items with work stealing: each thread starts with its static share and,
//! once done, takes the remaining items of the others one at a time from the back of
//! theirs, so a core that runs slow for a while loses the tail of its share instead of
//! holding up the pass. The queues are one `next | end << 32` word per thread.

use super::workers::with_team;
use super::{IN_PASS, TIMES, share, threads};
use std::sync::atomic::{AtomicU64, Ordering};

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

#[cfg(test)]
mod tests {
    use crate::team::*;
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::time::Duration;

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
}
