//! What the end of a step observes: thermo and tether rows, the slab profile and the mean
//! spring force over the averaging window, VTK frames and dump, contact frames, the CG
//! probes, the settled height. [`Runner::observes`] is the fusion logic's view of the same
//! cadences: every branch of [`Runner::observe`] that reads the state must be listed there,
//! or a fused step would hand it a state whose kick is not yet done.
//!
//! [`Observers`] are the accumulators that a checkpoint carries, so that a resumed run
//! reports the same figures as an uninterrupted one.

use super::contacts::contacts_due;
use super::profiles::instant_profile;
use super::tether::lattice_tether_row;
use super::thermo::thermo_row;
use super::{RunError, Runner, io};
use crate::probe::slab::{SlabAccumulator, surface_and_bulk};
use crate::scene::schema::Scene;
use crate::sim::Sim;
use serde::{Deserialize, Serialize};
use std::time::Instant;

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
}

impl Runner<'_> {
    /// The slab grid (created at the first profile or probe sample, fixed afterwards).
    fn ensure_slab(&mut self) {
        if self.obs.slab.is_none() {
            self.obs.slab = Some(SlabAccumulator::for_state(
                self.bin,
                &self.sim.state,
                self.floor,
            ));
        }
    }

    /// Whether anything reads the state at the end of step `step` (then that step must
    /// leave a synchronous state, see [`crate::schedule`]). Must cover every branch of
    /// [`Runner::observe`] that reads positions, velocities or forces.
    pub(super) fn observes(&self, step: u64, total: u64) -> bool {
        let sc = &self.scene.output;
        let settle = self.sim.model.settle_steps;
        step == total
            || step.is_multiple_of(sc.thermo_every)
            || (step >= self.profile_start && step.is_multiple_of(sc.profiles.every))
            || sc
                .frames
                .as_ref()
                .is_some_and(|f| step.is_multiple_of(f.every))
            || self.pcfg.due(step)
            || contacts_due(&self.scene, step)
            || (settle > 0 && step == settle)
    }

    pub(super) fn observe(&mut self, diag: bool) -> Result<(), RunError> {
        let step = self.sim.state.step;
        let out = self.scene.output.clone();
        let sc = &out;
        if diag {
            let (ov, _) = self.sim.forces.max_overlap();
            self.obs.max_overlap = self.obs.max_overlap.max(ov);
        }
        if step.is_multiple_of(sc.thermo_every) {
            let row = thermo_row(&self.sim);
            self.streams
                .thermo
                .row(&row)
                .map_err(io("writing thermo.csv"))?;
        }
        if let Some(t) = self.streams.tether.as_mut()
            && step.is_multiple_of(sc.tether_every)
            && self.sim.intruder_slot().is_some()
        {
            // the height the spring force was computed at (x may already be drifted)
            if self.sim.tethers.len() == 1 {
                let y = self.sim.tether_y;
                t.row(&[
                    format!("{:.10e}", self.sim.time()),
                    format!("{y:e}"),
                    format!("{:e}", self.sim.spring_force),
                ])
                .map_err(io("writing tether.csv"))?;
            } else {
                t.row(&lattice_tether_row(&self.sim))
                    .map_err(io("writing tether.csv"))?;
            }
        }
        if step >= self.profile_start {
            if !self.sim.tethers.is_empty() {
                if self.obs.spring_n == 0 {
                    self.obs.spring_t[0] = self.sim.time();
                }
                self.obs.spring_sum += if self.sim.tethers.len() == 1 {
                    self.sim.spring_force
                } else {
                    // a lattice: the mean over its intruders
                    let e = &self.sim.tether_each;
                    e.iter().map(|p| p.0).sum::<f64>() / e.len().max(1) as f64
                };
                self.obs.spring_n += 1;
                self.obs.spring_t[1] = self.sim.time();
            }
            if step.is_multiple_of(sc.profiles.every) {
                let gy = self.sim.model.gravity_at(step).y;
                self.ensure_slab();
                let t = self.sim.time();
                if let Some(s) = self.obs.slab.as_mut() {
                    s.sample(&self.sim.state, &self.sim.model, t, gy);
                }
            }
        }
        if let Some(fr) = sc.frames.clone()
            && step.is_multiple_of(fr.every)
        {
            self.sim.sync_world();
            if fr.vtk {
                self.obs.frame_steps.retain(|&k| k < step);
                self.obs.frame_steps.push(step);
                crate::output::frames::write_vtu(&self.opts.out, &self.sim, &self.obs.frame_steps)
                    .map_err(io("writing a VTK frame"))?;
            }
            if let Some(d) = self.streams.dump.as_mut() {
                let mut buf = Vec::new();
                crate::output::frames::append_dump(&mut buf, &self.sim)
                    .map_err(io("writing the dump"))?;
                d.text(&String::from_utf8_lossy(&buf))
                    .map_err(io("writing the dump"))?;
            }
        }
        if let Some(c) = self.streams.contacts.as_mut()
            && contacts_due(&self.scene, step)
        {
            c.text(&crate::output::contacts::frame(&self.sim))
                .map_err(io("writing contacts.dump"))?;
        }
        if self.pcfg.due(step) {
            let t0 = Instant::now();
            self.ensure_slab();
            self.obs
                .probes
                .observe(&self.pcfg, &self.scene, &self.sim, self.obs.slab.as_ref());
            self.sim.timers.add("probes", t0.elapsed());
        }
        let settle = self.sim.model.settle_steps;
        if settle > 0 && step == settle {
            let rows = instant_profile(&self.sim, self.floor, self.bin);
            self.obs.settled = surface_and_bulk(
                &rows,
                base_floor(&self.scene, &self.sim),
                self.sim.model.d_ref,
            );
        }
        Ok(())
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
