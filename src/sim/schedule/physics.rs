//! The physics systems of a step and their order (the module doc of [`crate::sim::schedule`]
//! shows the whole step); [`Phase`] is the only record of a fused step's state.

use crate::sim::Sim;
use crate::systems::contact_pass::{self as contact, fused_end};
use crate::systems::{gravity, integrate, tether};

/// Where a step stands between fused passes. Its fields are private to the schedule: outside
/// it a phase can only be asked whether the state is synchronous.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Phase {
    /// The next step's opening kick, drift and gravity are done (a fused step ended); the
    /// state is not synchronous and must not be observed.
    started: bool,
    /// This step's end (kick, and the next step's start) was done by the contact pass
    /// ([`crate::systems::contact_pass::fused_end`]); the schedule's kick is skipped once.
    ended: bool,
}

impl Phase {
    /// Whether the state is synchronous: positions, velocities and forces of one instant.
    pub fn synchronous(&self) -> bool {
        !self.started && !self.ended
    }
}

/// One system of the physics step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum System {
    KickDrift,
    Gravity,
    Broadphase,
    Contact,
    Tether,
    Kick,
}

impl System {
    pub fn name(self) -> &'static str {
        match self {
            System::KickDrift | System::Kick => "integrate",
            System::Broadphase => "broadphase",
            System::Gravity => "gravity",
            System::Contact => "contact",
            System::Tether => "tether",
        }
    }
}

/// The ordered systems of a scene.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Schedule {
    pub systems: Vec<System>,
}

impl Schedule {
    /// The systems a scene needs.
    pub fn for_scene(has_tether: bool) -> Schedule {
        let mut systems = vec![
            System::KickDrift,
            System::Gravity,
            System::Broadphase,
            System::Contact,
        ];
        if has_tether {
            systems.push(System::Tether);
        }
        systems.push(System::Kick);
        Schedule { systems }
    }

    /// The systems that compute forces at the current positions (used once before the first
    /// step of a fresh run, and by tests).
    pub fn force_systems(&self) -> impl Iterator<Item = System> + '_ {
        self.systems
            .iter()
            .copied()
            .filter(|s| !matches!(s, System::KickDrift | System::Kick))
    }
}

/// Run one system; `fuse` lets the closing kick start the next step (see the module doc).
pub fn run_system(sim: &mut Sim, s: System, diag: bool, fuse: bool) {
    let t0 = std::time::Instant::now();
    match s {
        // already done by the previous step's fused kick
        System::KickDrift | System::Gravity if sim.phase.started => {}
        System::KickDrift => integrate::kick_drift(&mut sim.state, &sim.model),
        System::Broadphase => {
            if sim.lists.needs_rebuild(&sim.state, sim.model.rebuild) {
                sim.lists.rebuild(&mut sim.state, &sim.model);
            }
        }
        System::Gravity => {
            let g = sim.model.gravity_at(sim.state.step);
            gravity::apply(&mut sim.state, &sim.model, g);
        }
        System::Contact
            if fused_end::applies(
                &sim.lists,
                &sim.state,
                sim.schedule.systems.contains(&System::Tether),
                fuse,
                diag,
            ) =>
        {
            let g_next = sim.model.gravity_at(sim.state.step + 1);
            fused_end::contact_and_finish(
                &mut sim.state,
                &mut sim.lists,
                &sim.model,
                &mut sim.forces,
                g_next,
            );
            sim.phase.ended = true;
            let split = sim.forces.fused_split.iter().map(|s| s.0);
            sim.timers.add_fused(t0.elapsed(), split);
            return;
        }
        System::Contact => contact::evaluate(
            sim.model.law,
            &mut sim.state,
            &mut sim.lists,
            &sim.model,
            &mut sim.forces,
            diag,
            None,
        ),
        System::Tether => {
            (sim.spring_force, sim.tether_y) =
                tether::apply(&mut sim.state, &sim.tethers, &mut sim.tether_each)
        }
        // done by the contact pass
        System::Kick if sim.phase.ended => {
            sim.phase.ended = false;
            return;
        }
        System::Kick => {
            let mode = if fuse {
                integrate::Finish::KickAndStart {
                    g_next: sim.model.gravity_at(sim.state.step + 1),
                }
            } else {
                integrate::Finish::Kick
            };
            integrate::finish(&mut sim.state, &mut sim.lists, &sim.model, mode);
        }
    }
    sim.timers.add(s.name(), t0.elapsed());
    sim.timers.add_passes(s.name());
}

/// One full step; with `fuse` the state is left mid-way into the next step (only
/// [`step`] again may follow, no observer).
pub fn step(sim: &mut Sim, diag: bool, fuse: bool) {
    for k in 0..sim.schedule.systems.len() {
        let s = sim.schedule.systems[k];
        run_system(sim, s, diag, fuse);
    }
    sim.phase.started = fuse;
    sim.state.step += 1;
}

/// Force evaluation at the current positions without moving anything (start of a run).
pub fn prime(sim: &mut Sim) {
    let systems: Vec<System> = sim.schedule.force_systems().collect();
    for s in systems {
        run_system(sim, s, true, false);
    }
    integrate::finish(
        &mut sim.state,
        &mut sim.lists,
        &sim.model,
        integrate::Finish::Gather,
    );
}
