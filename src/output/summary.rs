//! `summary.json`: the figures of a run, written atomically at the end (and at checkpoints).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The summary of a run. Field names carry their units.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    pub granlift_version: String,
    /// What made the run: commit, compiler, SIMD path, threads, CPU (absent in the summaries
    /// of granlift before provenance, hence the default).
    #[serde(default)]
    pub provenance: crate::output::provenance::Provenance,
    pub scene: String,
    /// Mobile particles other than the intruders (the bed's and explicit ones alike).
    pub particles: usize,
    /// All mobile particles (bed + explicit + intruder).
    pub mobile_particles: usize,
    pub glued_particles: usize,
    pub steps: u64,
    pub sim_time_s: f64,
    /// Wall time of the stepping loop, all sessions of a resumed run [s].
    pub wall_time_s: f64,
    /// Mobile particles × steps / wall time, this session.
    pub particle_steps_per_s: f64,
    pub threads: usize,
    /// Surface height of the time-averaged profile [m].
    pub h_c_m: Option<f64>,
    /// Mean solid fraction of the core (5 d_p from base and surface), time-averaged.
    pub phi_bulk: Option<f64>,
    /// Surface height and bulk φ at the end of the settling phase.
    pub h_c_settled_m: Option<f64>,
    pub phi_settled: Option<f64>,
    /// Largest overlap over the smaller diameter seen at any diagnostic step.
    pub max_overlap_over_d: f64,
    /// Final kinetic energy (translation + rotation) [J].
    pub kinetic_energy_j: f64,
    /// Final mean u_x of the mobile particles [m/s].
    pub mean_ux_m_s: f64,
    pub rebuilds: u64,
    /// Mean steps between list rebuilds.
    pub steps_per_rebuild: f64,
    /// Half-list entries per mobile particle at the end.
    pub neighbours_per_particle: f64,
    /// Averaging window of profiles.csv [s].
    pub profile_window_s: Option<[f64; 2]>,
    pub profile_samples: u64,
    /// Wall time by section [s].
    pub timing_s: BTreeMap<String, f64>,
    /// Tether statistics (intruder scenes).
    pub tether: Option<TetherSummary>,
    /// Further figures added by probes and evaluators.
    #[serde(flatten)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

/// Spring force statistics over the averaging window.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct TetherSummary {
    pub k_s_n_per_m: f64,
    pub y0_m: f64,
    /// Mean spring force F_s,y over the window [N].
    pub mean_spring_force_n: f64,
    /// Intruder weight m_I |g_y| [N].
    pub weight_n: f64,
    /// F_lift = −(F_s + F_g) normalised by ρ_I V_I |g_y| (mean over the window).
    pub lift_over_weight: f64,
    pub samples: u64,
    pub window_s: [f64; 2],
}
