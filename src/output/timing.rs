//! Per-stage wall time, printed at the end of a run like LAMMPS' timing breakdown.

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

/// Accumulated wall time per section.
#[derive(Debug, Clone, Default)]
pub struct Timers {
    pub secs: [f64; SECTIONS.len()],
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
    pub fn reset(&mut self) {
        self.secs = [0.0; SECTIONS.len()];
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
        s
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
