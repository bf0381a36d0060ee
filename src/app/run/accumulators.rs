//! The observers' accumulators that a checkpoint carries ([`Observers`]), so that a resumed
//! run reports the same figures as an uninterrupted one, and what several observers share:
//! the slab grid and the height of the base. The observers themselves are the files of
//! [`super::observers`].

use super::Runner;
use crate::probe::slab::SlabAccumulator;
use crate::scene::schema::Scene;
use crate::sim::Sim;
use serde::{Deserialize, Serialize};

/// Accumulators that a checkpoint must carry so that a resumed run reports the same figures.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct Observers {
    pub slab: Option<SlabAccumulator>,
    pub settled: Option<(f64, f64)>,
    pub max_overlap: f64,
    /// Σ F_s,y and count over the averaging window.
    pub spring_sum: f64,
    pub spring_n: u64,
    pub spring_t: [f64; 2],
    /// Wall time of earlier sessions [s].
    pub wall_before: f64,
    /// Coarse-graining probes.
    pub probes: crate::app::probes::ProbeSet,
    /// Steps at which VTK frames were written.
    pub frame_steps: Vec<u64>,
    /// The block series of the bulk figures, for their SEs (absent in older checkpoints).
    #[serde(default)]
    pub blocks: super::bulk_blocks::BulkBlocks,
    /// (t [s], φ_I averaged over the intruders) per sample of `phi_i.csv`.
    #[serde(default)]
    pub phi_i: Vec<[f64; 2]>,
}

impl Runner<'_> {
    /// The slab grid (created at the first profile or probe sample, fixed afterwards).
    pub(super) fn ensure_slab(&mut self) {
        if self.obs.slab.is_none() {
            self.obs.slab = Some(SlabAccumulator::for_state(
                self.bin,
                &self.sim.state,
                self.floor,
            ));
        }
    }
}

/// Height of the plate (the lowest floor), or of the lowest particle bottom without one [m].
pub(super) fn base_floor(_scene: &Scene, sim: &Sim) -> f64 {
    let plate = sim
        .model
        .walls
        .iter()
        .filter(|w| w.up)
        .map(|w| w.y)
        .fold(f64::INFINITY, f64::min);
    if plate.is_finite() {
        plate
    } else {
        (0..sim.state.n())
            .map(|a| sim.state.kin[a].x.y - sim.state.radius[a])
            .fold(f64::INFINITY, f64::min)
    }
}
