//! The watchdog: the limits (largest overlap over the smaller diameter, checked every so
//! many steps) that stop a run with a diagnosis instead of producing garbage.

use serde::{Deserialize, Serialize};

/// Limits that stop a run with a diagnosis instead of producing garbage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Watchdog {
    /// Largest allowed overlap over the smaller diameter of the pair.
    #[serde(default = "default_max_overlap")]
    pub max_overlap_d: f64,
    /// Check every this many steps.
    #[serde(default = "default_watch_every")]
    pub every: u64,
}

impl Default for Watchdog {
    fn default() -> Self {
        Watchdog {
            max_overlap_d: default_max_overlap(),
            every: default_watch_every(),
        }
    }
}

fn default_max_overlap() -> f64 {
    0.25
}
fn default_watch_every() -> u64 {
    100
}
