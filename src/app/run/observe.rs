//! What the end of a step observes: thermo and tether rows, the slab profile and the mean
//! spring force over the averaging window, VTK frames and dump, contact frames, the CG
//! probes, the settled height. [`Runner::declare`] states each observer's cadence and what
//! it reads, once; [`crate::schedule::ObserverSchedule::plan`] derives from it both which
//! observers run at a step's end and whether the step may be fused.
//!
//! [`Observers`] are the accumulators that a checkpoint carries, so that a resumed run
//! reports the same figures as an uninterrupted one.

use super::profiles::instant_profile;
use super::tether::lattice_tether_row;
use super::thermo::thermo_row;
use super::{RunError, Runner, io};
use crate::app::adaptive_stop::StopRule;
use crate::probe::slab::{SlabAccumulator, surface_and_bulk};
use crate::scene::schema::Scene;
use crate::schedule::{Cadence, Declared, Needs, Observer, ObserverSchedule, StepPlan};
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
    /// The block series of the bulk figures, for their SEs (absent in older checkpoints).
    #[serde(default)]
    pub blocks: super::bulk_blocks::BulkBlocks,
    /// (t [s], φ_I averaged over the intruders) per sample of `phi_i.csv`.
    #[serde(default)]
    pub phi_i: Vec<[f64; 2]>,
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

    /// Every observer of this run with its cadence and what it reads: the one declaration
    /// from which [`crate::schedule::ObserverSchedule::plan`] derives both which observers run
    /// at the end of a step and whether that step may be fused. An observer the scene does
    /// not configure is not declared (and so never runs).
    pub(super) fn declare(&self, stop: Option<&StopRule>) -> ObserverSchedule {
        let sc = &self.scene.output;
        let model = &self.sim.model;
        let from = self.profile_start;
        let mut v = vec![
            Declared::new(
                Observer::Watchdog,
                Cadence::every(self.scene.watchdog.every),
                Needs::STATE_AND_CONTACTS,
            ),
            Declared::new(
                Observer::Thermo,
                Cadence::every(sc.thermo_every),
                Needs::STATE_AND_CONTACTS,
            ),
        ];
        if self.streams.tether.is_some() && self.sim.intruder_slot().is_some() {
            v.push(Declared::new(
                Observer::TetherRow,
                Cadence::every(sc.tether_every),
                Needs::STEP_RESULTS,
            ));
        }
        if !self.sim.tethers.is_empty() {
            v.push(Declared::new(
                Observer::SpringMean,
                Cadence::Every { every: 1, from },
                Needs::STEP_RESULTS,
            ));
        }
        v.push(Declared::new(
            Observer::SlabProfile,
            Cadence::Every {
                every: sc.profiles.every,
                from,
            },
            Needs::STATE,
        ));
        if let Some(f) = &sc.frames {
            v.push(Declared::new(
                Observer::Frames,
                Cadence::every(f.every),
                Needs::STATE,
            ));
        }
        if let Some(c) = &sc.contacts {
            v.push(Declared::new(
                Observer::ContactFrames,
                Cadence::every(c.every),
                Needs::STATE_AND_CONTACTS,
            ));
        }
        if let Some(c) = self.pcfg.cadence() {
            v.push(Declared::new(
                Observer::Probes,
                c,
                Needs::STATE_AND_CONTACTS,
            ));
        }
        // φ_I of the intruders at every 4th point-probe sample (a Voronoi cell costs about as
        // much as a probe sample; φ_I changes on the probe's time scale or slower)
        if let (Some((every, from)), false) = (self.pcfg.point, self.sim.tethers.is_empty()) {
            v.push(Declared::new(
                Observer::IntruderCell,
                Cadence::Every {
                    every: 4 * every,
                    from,
                },
                Needs::STATE,
            ));
        }
        if model.settle_steps > 0 {
            v.push(Declared::new(
                Observer::Settled,
                Cadence::At(model.settle_steps),
                Needs::STATE,
            ));
        }
        if let Some(r) = stop {
            v.push(Declared::new(
                Observer::AdaptiveStop,
                r.cadence(),
                Needs::STATE,
            ));
        }
        v.push(Declared::new(
            Observer::Checkpoint,
            Cadence::OnRequest,
            Needs::STATE,
        ));
        v.push(Declared::new(
            Observer::End,
            Cadence::At(model.total_steps),
            Needs::STATE,
        ));
        ObserverSchedule::new(v)
    }

    /// Run the observers of `plan` that record (the step loop runs the watchdog, the
    /// adaptive stop, the checkpoint and the end itself, since they may end the run).
    pub(super) fn observe(&mut self, plan: &StepPlan) -> Result<(), RunError> {
        // the plan's promise: an unfused step leaves a synchronous state for its observers
        assert!(plan.fused || self.sim.phase.synchronous());
        if plan.diagnostics {
            let (ov, _) = self.sim.forces.max_overlap();
            self.obs.max_overlap = self.obs.max_overlap.max(ov);
        }
        for o in plan.due() {
            match o {
                Observer::Thermo => self.thermo()?,
                Observer::TetherRow => self.tether_row()?,
                Observer::SpringMean => self.spring_mean(),
                Observer::SlabProfile => self.slab_profile(),
                Observer::Frames => self.frames()?,
                Observer::ContactFrames => self.contact_frame()?,
                Observer::Probes => self.probes(),
                Observer::IntruderCell => self.intruder_cell(),
                Observer::Settled => self.settled(),
                Observer::Watchdog
                | Observer::AdaptiveStop
                | Observer::Checkpoint
                | Observer::End => {}
            }
        }
        Ok(())
    }

    fn thermo(&mut self) -> Result<(), RunError> {
        let row = thermo_row(&self.sim);
        self.streams
            .thermo
            .row(&row)
            .map_err(io("writing thermo.csv"))
    }

    fn tether_row(&mut self) -> Result<(), RunError> {
        let Some(t) = self.streams.tether.as_mut() else {
            return Ok(());
        };
        // the height the spring force was computed at (x may already be drifted)
        if self.sim.tethers.len() == 1 {
            let y = self.sim.tether_y;
            t.row(&[
                format!("{:.10e}", self.sim.time()),
                format!("{y:e}"),
                format!("{:e}", self.sim.spring_force),
            ])
            .map_err(io("writing tether.csv"))
        } else {
            t.row(&lattice_tether_row(&self.sim))
                .map_err(io("writing tether.csv"))
        }
    }

    fn spring_mean(&mut self) {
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

    fn slab_profile(&mut self) {
        let gy = self.sim.model.gravity_at(self.sim.state.step).y;
        self.ensure_slab();
        let t = self.sim.time();
        if let Some(s) = self.obs.slab.as_mut() {
            s.sample(&self.sim.state, &self.sim.model, t, gy);
        }
        self.slab_block();
    }

    fn frames(&mut self) -> Result<(), RunError> {
        let Some(fr) = self.scene.output.frames.clone() else {
            return Ok(());
        };
        let step = self.sim.state.step;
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
        Ok(())
    }

    fn contact_frame(&mut self) -> Result<(), RunError> {
        match self.streams.contacts.as_mut() {
            Some(c) => c
                .text(&crate::output::contacts::frame(&self.sim))
                .map_err(io("writing contacts.dump")),
            None => Ok(()),
        }
    }

    fn probes(&mut self) {
        let t0 = Instant::now();
        self.ensure_slab();
        self.obs
            .probes
            .observe(&self.pcfg, &self.scene, &self.sim, self.obs.slab.as_ref());
        self.cg_block();
        self.sim.timers.add("probes", t0.elapsed());
    }

    fn intruder_cell(&mut self) {
        let t0 = Instant::now();
        let sim = &self.sim;
        let (sites, b) = crate::lift::intruder_cell::sites(&sim.state, &sim.model);
        let each: Vec<f64> = sim
            .tethers
            .iter()
            .map(|t| {
                let slot = sim.state.slot_of_id[t.id as usize] as usize;
                crate::lift::intruder_cell::phi_i(&sites, &b, slot)
            })
            .collect();
        let mean = each.iter().sum::<f64>() / each.len() as f64;
        self.obs.phi_i.push([sim.time(), mean]);
        self.sim.timers.add("probes", t0.elapsed());
    }

    fn settled(&mut self) {
        let rows = instant_profile(&self.sim, self.floor, self.bin);
        self.obs.settled = surface_and_bulk(
            &rows,
            base_floor(&self.scene, &self.sim),
            self.sim.model.d_ref,
        );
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
