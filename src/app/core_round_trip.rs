//! The round trip of one cache line between two threads, printed by `granlift bench` on two
//! or more threads.
//!
//! Two threads take turns writing a counter the other spins on (each on its own 64-byte
//! line), so one round is two line transfers between the cores that run them. On a machine
//! of its own the figure is fixed by the chip (cores of one CCX or die share a cache, across
//! dies or sockets it is several times longer). On a VM it says where the host has placed
//! the vCPUs at that moment, which can change within minutes and changes two-thread speed
//! (the measurements: docs/performance.md). Measured before and after the timed steps, it
//! tells a two-thread figure taken with near cores from one taken with far ones.

use crate::app::median::median;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// A counter alone on its cache line.
#[repr(align(64))]
struct Line(AtomicU64);

/// Rounds per batch.
const ROUNDS: u64 = 20_000;
/// Batches; the result is the median of their means.
const BATCHES: usize = 5;

/// Median round trip in ns ([`BATCHES`] batches of [`ROUNDS`] rounds), or `None` where fewer
/// than two CPUs are available to this process (the two threads would then take turns on one
/// core, which measures the scheduler) or a batch takes over 1 s (a loaded machine; the
/// partner thread then stops at once).
pub fn round_trip_ns() -> Option<f64> {
    // let the team's workers, which spin for `team::SPIN` after a pass, go to sleep first
    std::thread::sleep(3 * crate::team::SPIN);
    measure(ROUNDS, BATCHES, Duration::from_secs(1))
}

/// Median over `batches` of the mean round trip of `rounds` rounds [ns]; `None` with fewer
/// than two CPUs or when a batch takes longer than `limit`.
fn measure(rounds: u64, batches: usize, limit: Duration) -> Option<f64> {
    if std::thread::available_parallelism().map_or(1, |n| n.get()) < 2 || batches == 0 {
        return None;
    }
    let ping = Line(AtomicU64::new(0));
    let pong = Line(AtomicU64::new(0));
    // set by the measuring side when it is done or gives up, so that the partner never spins
    // on after it (a drop guard: also on an early return)
    let stop = AtomicBool::new(false);
    struct Stop<'a>(&'a AtomicBool);
    impl Drop for Stop<'_> {
        fn drop(&mut self) {
            self.0.store(true, Ordering::Release);
        }
    }
    let total = rounds * batches as u64;
    std::thread::scope(|s| {
        s.spawn(|| {
            for i in 1..=total {
                while ping.0.load(Ordering::Acquire) != i {
                    if stop.load(Ordering::Acquire) {
                        return;
                    }
                    std::hint::spin_loop();
                }
                pong.0.store(i, Ordering::Release);
            }
        });
        let _stop = Stop(&stop);
        let mut means = Vec::with_capacity(batches);
        for b in 0..batches as u64 {
            let t0 = Instant::now();
            for i in b * rounds + 1..=(b + 1) * rounds {
                ping.0.store(i, Ordering::Release);
                while pong.0.load(Ordering::Acquire) != i {
                    if t0.elapsed() > limit {
                        return None;
                    }
                    std::hint::spin_loop();
                }
            }
            means.push(t0.elapsed().as_secs_f64() * 1e9 / rounds as f64);
        }
        Some(median(&mut means))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_measured_where_two_cpus_are_available() {
        let two = std::thread::available_parallelism().map_or(1, |n| n.get()) >= 2;
        // few rounds and a long limit: other tests may share the two cores, and then a round
        // can wait for a scheduler slice (~ms)
        match measure(200, 3, Duration::from_secs(20)) {
            // a line transfer between cores takes tens of ns at least; 0.1 s per round would
            // be a broken loop, not a slow machine
            Some(ns) => assert!(two && ns > 10.0 && ns < 1e8, "{ns} ns"),
            None => assert!(!two, "two CPUs but no measurement"),
        }
        assert_eq!(measure(200, 0, Duration::from_secs(1)), None);
    }
}
