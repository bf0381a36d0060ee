//! Per-stage wall time, printed at the end of a run like LAMMPS' timing breakdown.

use crate::team::PassTimes;
use std::time::Duration;

/// Sections of the breakdown, in print order.
pub const SECTIONS: [&str; 8] = [
    "contact",
    "broadphase",
    "integrate",
    "gravity",
    "tether",
    "probes",
    "output",
    "other",
];

/// Shares of a loop's wall time (fractions, 0–1) from the thread timing: see
/// [`Timers::thread_table`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ThreadSummary {
    /// Threads of the widest parallel pass.
    pub threads: usize,
    /// Time outside the parallel passes.
    pub serial: f64,
    /// Σ over passes of the slowest part's busy time − the mean part's.
    pub imbalance: f64,
    /// Σ over passes of pass wall time − slowest part (wake-up and join).
    pub overhead: f64,
    /// Σ busy / (threads × wall).
    pub efficiency: f64,
    /// Work items taken from another thread's share.
    pub stolen: u64,
}

/// Accumulated wall time per section, and the parallel passes' times per section.
#[derive(Debug, Clone, Default)]
pub struct Timers {
    pub secs: [f64; SECTIONS.len()],
    pub passes: [PassTimes; SECTIONS.len()],
    /// The last pass of [`Self::add_fused`] (workspace).
    fused: PassTimes,
}

impl Timers {
    fn index(name: &str) -> usize {
        SECTIONS
            .iter()
            .position(|s| *s == name)
            .unwrap_or(SECTIONS.len() - 1)
    }
    /// Add a duration to a section.
    #[inline]
    pub fn add(&mut self, name: &str, d: Duration) {
        self.secs[Self::index(name)] += d.as_secs_f64();
    }
    pub fn get(&self, name: &str) -> f64 {
        self.secs[Self::index(name)]
    }
    /// Start afresh (pass times of this thread not yet taken are dropped too).
    pub fn reset(&mut self) {
        *self = Timers::default();
        crate::team::drain_times(&mut PassTimes::default());
    }
    /// Take the thread team's pass times since the last call into section `name`.
    #[inline]
    pub fn add_passes(&mut self, name: &str) {
        crate::team::drain_times(&mut self.passes[Self::index(name)]);
    }
    /// Account one pass that did the contacts and then the end of step
    /// ([`crate::systems::contact_pass::fused_end`]), `wall` long, in which thread b's contacts took
    /// `split[b].0` seconds and its wait for the other threads' contacts `split[b].1`: each
    /// thread's busy time splits into contact and integrate (the wait is not busy: it shows
    /// as imbalance); the slowest contact part, and the wake-up and join, go to contact's
    /// wall time, the rest of the slowest part to integrate's. A thread's end of step
    /// overlaps the other threads' contacts, so its integrate busy time may exceed
    /// integrate's critical path; each thread's sum over both stays within the pass's, and
    /// the totals (imbalance, efficiency) are those of the one pass.
    pub fn add_fused(&mut self, wall: Duration, split: impl Iterator<Item = (f64, f64)> + Clone) {
        let p = &mut self.fused;
        p.clear();
        crate::team::drain_times(p);
        let cmax = split.clone().fold(0.0, |m, s| s.0.max(m)).min(p.critical);
        let rest = p.critical - cmax;
        let (c, e) = (Self::index("contact"), Self::index("integrate"));
        self.secs[c] += (wall.as_secs_f64() - rest).max(0.0);
        self.secs[e] += rest;
        let nt = p.busy.len();
        for (k, wall_k, critical_k) in [(c, p.wall - rest, cmax), (e, rest, rest)] {
            let q = &mut self.passes[k];
            q.passes += p.passes;
            q.wall += wall_k;
            q.critical += critical_k;
            if q.busy.len() < nt {
                q.busy.resize(nt, 0.0);
            }
        }
        for (b, (cb, wb)) in split.enumerate().take(nt) {
            let cb = cb.min(p.busy[b]);
            self.passes[c].busy[b] += cb;
            self.passes[e].busy[b] += (p.busy[b] - cb - wb).max(0.0);
        }
    }
    /// Threads of the widest parallel pass timed (0 when none ran on two or more).
    pub fn pass_threads(&self) -> usize {
        self.passes.iter().map(|p| p.busy.len()).max().unwrap_or(0)
    }
    /// The thread timing table, like LAMMPS' "Thread timing breakdown": per section with
    /// parallel passes, the busy time of the threads in them (min, avg, max over threads),
    /// `%varavg` = 100 (max − avg) / avg, the wall time inside the passes and the section's
    /// time outside them (serial). Then, over the whole loop of `total` seconds: the serial
    /// time, the load imbalance Σ (slowest part − mean part) and the pass overhead
    /// (wake-up and join: pass wall − slowest part), each as a share of the wall time, and
    /// the parallel efficiency Σ busy / (threads × wall). Empty without parallel passes.
    pub fn thread_table(&self, total: f64) -> String {
        let nt = self.pass_threads();
        if nt < 2 {
            return String::new();
        }
        let mut s = format!(
            "Thread timing ({nt} threads; busy time of each thread in the parallel passes)\n\
             Section    |  min time  |  avg time  |  max time  | %varavg | in passes  |   serial\n\
             -----------+------------+------------+------------+---------+------------+-----------\n"
        );
        for (k, name) in SECTIONS.iter().enumerate() {
            let p = &self.passes[k];
            if p.passes == 0 {
                continue;
            }
            let mut b = p.busy.clone();
            b.resize(nt, 0.0);
            let (min, max) = b.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
            let avg = b.iter().sum::<f64>() / nt as f64;
            s += &format!(
                "{:<10} | {:>10.3} | {:>10.3} | {:>10.3} | {:>7.1} | {:>10.3} | {:>9.3}\n",
                name,
                min,
                avg,
                max,
                100.0 * (max - avg) / avg.max(1e-300),
                p.wall,
                (self.secs[k] - p.wall).max(0.0)
            );
        }
        let t = self.thread_summary(total);
        s += &format!(
            "of the wall time: serial {:.1} %, load imbalance {:.1} %, pass overhead {:.1} %; parallel efficiency {:.1} %; {} work items stolen\n",
            100.0 * t.serial,
            100.0 * t.imbalance,
            100.0 * t.overhead,
            100.0 * t.efficiency,
            t.stolen
        );
        s
    }

    /// The last line of [`Self::thread_table`] as numbers, for a loop of `total` seconds.
    pub fn thread_summary(&self, total: f64) -> ThreadSummary {
        let nt = self.pass_threads().max(1);
        let (mut serial, mut busy, mut imbalance, mut overhead) = (0.0, 0.0, 0.0, 0.0);
        for (k, p) in self.passes.iter().enumerate() {
            serial += (self.secs[k] - p.wall).max(0.0);
            let sum: f64 = p.busy.iter().sum();
            busy += sum;
            if p.passes > 0 {
                imbalance += p.critical - sum / nt as f64;
                overhead += p.wall - p.critical;
            }
        }
        // loop time outside every section (bookkeeping) is serial too
        let accounted: f64 = self.secs.iter().sum();
        serial += (total - accounted).max(0.0);
        let frac = |x: f64| x / total.max(1e-12);
        ThreadSummary {
            threads: nt,
            serial: frac(serial),
            imbalance: frac(imbalance),
            overhead: frac(overhead),
            efficiency: frac(busy / nt as f64),
            stolen: self.passes.iter().map(|p| p.stolen).sum(),
        }
    }
    /// The breakdown table for a loop that took `total` seconds (time not in any section
    /// goes to "other").
    pub fn table(&self, total: f64) -> String {
        let accounted: f64 = self.secs[..SECTIONS.len() - 1].iter().sum();
        let mut s =
            String::from("Section    |  time (s)  | %total\n-----------+------------+-------\n");
        for (k, name) in SECTIONS.iter().enumerate() {
            let t = if k == SECTIONS.len() - 1 {
                self.secs[k] + (total - accounted).max(0.0)
            } else {
                self.secs[k]
            };
            if t == 0.0 && k != 0 {
                continue;
            }
            s += &format!(
                "{:<10} | {:>10.3} | {:>6.2}\n",
                name,
                t,
                100.0 * t / total.max(1e-12)
            );
        }
        s + &self.thread_table(total)
    }
    /// The breakdown as (section, seconds).
    pub fn pairs(&self, total: f64) -> Vec<(String, f64)> {
        let accounted: f64 = self.secs[..SECTIONS.len() - 1].iter().sum();
        SECTIONS
            .iter()
            .enumerate()
            .map(|(k, n)| {
                let t = if k == SECTIONS.len() - 1 {
                    self.secs[k] + (total - accounted).max(0.0)
                } else {
                    self.secs[k]
                };
                (n.to_string(), t)
            })
            .collect()
    }
}
