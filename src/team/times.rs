//! The pass times of the team: per driving thread, the passes on two or more threads, their
//! wall time, the critical path (Σ of the slowest part's busy time: the wall time with no
//! wake-up or join latency), each thread's busy time and the items stolen, for the thread
//! timing table of `granlift bench` and `run`.

use super::TIMES;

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
    /// Items of [`super::run_items`] passes done by a thread other than the one whose share they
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

#[cfg(test)]
mod tests {
    use crate::team::*;
    use std::time::Duration;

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
}
