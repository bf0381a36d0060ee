//! A simulation: the scene, its resolved model, the World, the dense state, the workspace
//! and the schedule.

pub mod checkpoint;
pub mod schedule;
pub mod timing;

use self::schedule::Schedule;
use self::timing::Timers;
use crate::scene::resolve::{Model, resolve};
use crate::scene::schema::Scene;
use crate::state::State;
use crate::systems::broadphase::Lists;
use crate::systems::contact_pass::forces::ForceWork;
use crate::systems::tether::TetherSpec;
use crate::world::components::{ParticleId, Tether};
use crate::world::{BuildError, build_world};
use hecs::World;

/// Everything a running simulation holds.
pub struct Sim {
    pub scene: Scene,
    pub model: Model,
    /// Entities and components (synced from `state` by [`Sim::sync_world`]).
    pub world: World,
    /// What a checkpoint holds.
    pub state: State,
    /// Workspace: neighbour lists (their histories are state, see `Lists::export_history`).
    pub lists: Lists,
    pub forces: ForceWork,
    pub schedule: Schedule,
    pub timers: Timers,
    pub tethers: Vec<TetherSpec>,
    /// Spring force F_s,y of the (first) tether at the last evaluation [N].
    pub spring_force: f64,
    /// Workspace: (F_s,y [N], y [m]) of every tether at the last evaluation, in the order of
    /// `tethers`.
    pub tether_each: Vec<(f64, f64)>,
    /// What a warm start with insertion did.
    pub inserted: Option<crate::world::insert::Insertion>,
    /// Where the step stands between fused passes (read-only outside the schedule).
    pub phase: schedule::Phase,
    /// The intruder's height at the last force evaluation [m].
    pub tether_y: f64,
}

impl Sim {
    /// Build a fresh simulation from a validated scene and compute the initial forces.
    pub fn new(scene: Scene) -> Result<Sim, BuildError> {
        let mut sim = Sim::built(scene)?;
        sim.lists.rebuild(&mut sim.state, &sim.model);
        schedule::prime(&mut sim);
        sim.timers.reset();
        Ok(sim)
    }

    /// The scene resolved and built into its World and state (no forces computed yet, no
    /// list built): the start shared by a fresh run, a resume and a warm start.
    fn built(scene: Scene) -> Result<Sim, BuildError> {
        let model = resolve(&scene);
        let world = build_world(&scene, &model)?;
        Ok(Sim::from_world(scene, model, world))
    }

    /// A simulation over an existing World (no forces computed yet, no list built).
    pub fn from_world(scene: Scene, model: Model, world: World) -> Sim {
        let state = State::from_world(&world, &model);
        let mut tethers: Vec<TetherSpec> = world
            .query::<(&ParticleId, &Tether)>()
            .iter()
            .map(|(id, t)| TetherSpec {
                id: id.0,
                k_s: t.k_s,
                y0: t.y0,
                k_z: t.k_z,
                z0: t.z0,
                lz: model.lz,
            })
            .collect();
        // in id order (the intruder lattice's order), whatever the World's storage order
        tethers.sort_by_key(|t| t.id);
        let history = model.law.history();
        let lists = Lists::new(&model, history);
        let schedule = Schedule::for_scene(!tethers.is_empty());
        Sim {
            scene,
            model,
            world,
            state,
            lists,
            forces: ForceWork::default(),
            schedule,
            timers: Timers::default(),
            tethers,
            spring_force: 0.0,
            tether_each: Vec::new(),
            inserted: None,
            phase: schedule::Phase::default(),
            tether_y: 0.0,
        }
    }

    /// A simulation continuing from a checkpoint of the same scene.
    pub fn from_checkpoint(
        scene: Scene,
        ck: &crate::sim::checkpoint::Checkpoint,
    ) -> Result<Sim, BuildError> {
        let mut sim = Sim::built(scene)?;
        if ck.state.n() != sim.state.n() || ck.state.glued.len() != sim.state.glued.len() {
            return Err(BuildError(format!(
                "the checkpoint holds {} mobile and {} glued particles, the scene builds {} and {}",
                ck.state.n(),
                ck.state.glued.len(),
                sim.state.n(),
                sim.state.glued.len()
            )));
        }
        sim.restore(ck.state.clone(), ck, &ck.history, &ck.roll_history);
        sim.sync_world();
        sim.timers.reset();
        Ok(sim)
    }

    /// Continue exactly where a checkpoint left off: its state, its neighbour lists (the
    /// contact histories `history` and rolling displacements `roll`, by id, and the list's
    /// build bookkeeping) and the spring
    /// force. Shared by [`Sim::from_checkpoint`] and a [`Sim::warm_start`] that inserts
    /// nothing, so that both resume bit for bit.
    fn restore(
        &mut self,
        st: State,
        ck: &crate::sim::checkpoint::Checkpoint,
        history: &[(u32, u32, glam::DVec3)],
        roll: &[(u32, u32, glam::DVec3)],
    ) {
        self.state = st;
        let c = ck.meta.common;
        self.lists.restore(
            &self.state,
            &self.model,
            history,
            roll,
            ck.meta.rebuilds,
            ck.meta.last_build_step,
            glam::DVec3::new(c[0], c[1], c[2]),
            ck.meta.advect.clone(),
        );
        self.spring_force = ck.meta.spring_force;
    }

    /// A simulation of `scene` starting from the state of another run (`--from`): the
    /// particles, their contacts and the time come from the checkpoint; the rest (probes,
    /// outputs, duration) from the scene. If the scene has an intruder and the state has not,
    /// it is inserted (see [`crate::world::insert`]). The glued spheres must be the scene's
    /// (same base); their ids are renumbered to this scene's.
    pub fn warm_start(
        scene: Scene,
        ck: &crate::sim::checkpoint::Checkpoint,
    ) -> Result<Sim, BuildError> {
        let mut sim = Sim::built(scene)?;
        let fresh_glued = sim.state.glued.id.clone();
        // the scene's intruders that the state to start from lacks (all or none)
        let missing: Vec<TetherSpec> = sim
            .tethers
            .iter()
            .filter(|t| !ck.state.id.contains(&t.id))
            .copied()
            .collect();
        let expected = sim.state.n() - missing.len();
        if ck.state.n() != expected || ck.state.glued.len() != fresh_glued.len() {
            return Err(BuildError(format!(
                "the state to start from holds {} mobile and {} glued particles; this scene needs {expected} and {} (same bed and base)",
                ck.state.n(),
                ck.state.glued.len(),
                fresh_glued.len()
            )));
        }
        let mut st = ck.state.clone();
        // glued ids: the checkpoint's k-th glued sphere is this scene's k-th
        let map: std::collections::BTreeMap<u32, u32> = st
            .glued
            .id
            .iter()
            .copied()
            .zip(fresh_glued.iter().copied())
            .collect();
        let remap = |v: &[(u32, u32, glam::DVec3)]| -> Vec<(u32, u32, glam::DVec3)> {
            v.iter()
                .map(|&(o, p, h)| (o, map.get(&p).copied().unwrap_or(p), h))
                .collect()
        };
        let mut history = remap(&ck.history);
        let mut roll = remap(&ck.roll_history);
        st.glued.id = fresh_glued;
        match missing.is_empty() {
            true => sim.restore(st, ck, &history, &roll),
            false => {
                let sp = sim.model.intruder_species.unwrap_or(0);
                let i = sim
                    .scene
                    .intruder
                    .clone()
                    .unwrap_or_else(|| unreachable!("a tether comes from the intruder"));
                let centres =
                    crate::scene::intruder_lattice::centres(&i, sim.model.lx, sim.model.lz);
                let mut all = crate::world::insert::Insertion::default();
                for (t, centre) in missing.iter().zip(centres) {
                    let ins = crate::world::insert::insert_intruder(
                        &mut st,
                        &mut history,
                        &sim.model,
                        sp,
                        t.id,
                        centre,
                    );
                    all.moved.extend(ins.moved);
                    all.surface_y = ins.surface_y;
                }
                sim.state = st;
                // a fresh list from the new positions, the old contacts carried over by id
                // (the moved particles' rolling displacements dropped, as their ξ were by
                // `insert_intruder`)
                let moved: std::collections::BTreeSet<u32> = all.moved.iter().copied().collect();
                roll.retain(|(o, p, _)| !moved.contains(o) && !moved.contains(p));
                sim.inserted = Some(all);
                sim.lists
                    .rebuild_with_histories(&mut sim.state, &sim.model, &history, &roll);
                crate::sim::schedule::prime(&mut sim);
            }
        }
        sim.sync_world();
        sim.timers.reset();
        Ok(sim)
    }

    /// Advance one step; `diag` fills contact diagnostics and records. The state is
    /// synchronous afterwards (x, v, ω, F of the same step).
    pub fn step(&mut self, diag: bool) {
        schedule::step(self, diag, false);
    }

    /// Advance one step and start the next in the same pass (faster); the state is not
    /// observable until a [`Sim::step`] follows.
    pub fn step_fused(&mut self, diag: bool) {
        schedule::step(self, diag, true);
    }

    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.state.step as f64 * self.model.dt
    }

    /// Write the dense state back to the World's components.
    pub fn sync_world(&mut self) {
        self.state
            .write_back(&mut self.world, self.model.lx, self.model.lz);
    }

    /// Slot of the intruder (the first tethered particle), if any.
    pub fn intruder_slot(&self) -> Option<usize> {
        self.tethers
            .first()
            .map(|t| self.state.slot_of_id[t.id as usize] as usize)
    }
}
