//! Time stepping: dt, the duration, the integrator, the adaptive stop on the lift's
//! standard error (`until_se`) and the settling stage before the chute is inclined.

use serde::{Deserialize, Serialize};

/// Time stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Time step [s].
    pub dt: f64,
    /// Simulated time of the run, settling included [s].
    pub duration: f64,
    /// The step scheme.
    #[serde(default)]
    pub integrator: Integrator,
    /// An optional settling phase at the start with another inclination.
    #[serde(default)]
    pub settle: Option<Settle>,
    /// Allow dt > t_c/10 (for deliberate accuracy and stability studies only).
    #[serde(default)]
    pub unsafe_dt: bool,
    /// Adaptive stop of an intruder run: end as soon as the lift SE reaches a target
    /// (`duration` is then the time cap). See docs/statistics.md. Left out of the written
    /// form when absent, so that the scenes (and their hashes) of runs without it are unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until_se: Option<UntilSe>,
}

/// The adaptive stop: the lift's SE (over the tether series from the averaging start
/// `output.profiles.start`) is evaluated at the steps that are multiples of `check_every`,
/// and the run ends at the first such step where it is at most `se` and the average spans at
/// least `min_t_over_tau` integrated correlation times (an SE over fewer is not trusted: the
/// estimate of τ itself is then too uncertain, docs/statistics.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UntilSe {
    /// Target SE of F_lift/(m_I g_y).
    pub se: f64,
    /// Check cadence [steps]; a multiple of `output.tether_every`.
    #[serde(default = "default_check_every")]
    pub check_every: u64,
    /// The least T/τ (averaging time over correlation time) at which the run may stop.
    #[serde(default = "default_min_t_over_tau")]
    pub min_t_over_tau: f64,
    /// The least averaging time T [s] at which the run may stop. The correlation time is
    /// estimated from the series itself, which cannot show fluctuations slower than a fraction
    /// of its length: two 2 s averages of the same d_I/d_p = 8 case (summation order only)
    /// differed by 7 of their SEs. A floor on T lets the estimator see slow modes.
    #[serde(default = "default_min_avg_s")]
    pub min_avg_s: f64,
}

fn default_check_every() -> u64 {
    10_000
}

fn default_min_avg_s() -> f64 {
    10.0
}

fn default_min_t_over_tau() -> f64 {
    50.0
}

/// The step scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Integrator {
    /// Common velocity Verlet: contact forces at x(t+dt) with the half-step velocities.
    #[default]
    VelocityVerlet,
    /// The synchronized step of Vyas et al. (2025) / LAMMPS `synchronized_verlet`: contact
    /// kinematics at the half step, forces along the full-step normal.
    Synchronized,
}

/// A settling phase: gravity uses `theta_deg` until `duration`, then the scene's θ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settle {
    /// Length of the settling phase [s].
    pub duration: f64,
    /// Inclination during settling [degrees].
    #[serde(default)]
    pub theta_deg: f64,
}
