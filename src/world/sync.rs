//! The World and the dense state, in step: [`State::from_world`] packs the entities'
//! components into the state's arrays (mobile particles by id, small first; glued spheres
//! by id), [`State::write_back`] writes positions, velocities, spins and forces back before
//! an output reads the World. The state is the truth during a run; the World is synced from
//! it, never the other way, except when a simulation is built.

use super::components::*;
use crate::scene::resolve::Model;
use crate::state::{GluedSet, Kin, State, wrap_point};
use glam::DVec3;
use hecs::World;

impl State {
    /// Dense arrays from the World's entities: mobile particles by id, small first.
    pub fn from_world(world: &World, model: &Model) -> State {
        let mut mobile: Vec<(u32, u8, DVec3, DVec3, DVec3)> = world
            .query::<(
                &ParticleId,
                &SpeciesId,
                &Position,
                &Velocity,
                &AngularVelocity,
            )>()
            .without::<&Glued>()
            .iter()
            .map(|(id, s, x, v, w)| (id.0, s.0, x.0, v.0, w.0))
            .collect();
        mobile.sort_by_key(|m| (State::is_large(model, m.1 as usize), m.0));
        let mut glued: Vec<(u32, u8, DVec3)> = world
            .query::<(&ParticleId, &SpeciesId, &Position, &Glued)>()
            .iter()
            .map(|(id, s, x, _)| (id.0, s.0, x.0))
            .collect();
        glued.sort_by_key(|g| g.0);
        let n_small = mobile
            .iter()
            .filter(|m| !State::is_large(model, m.1 as usize))
            .count();
        let n = mobile.len();
        let mut st = State {
            step: 0,
            id: mobile.iter().map(|m| m.0).collect(),
            species: mobile.iter().map(|m| m.1).collect(),
            radius: mobile
                .iter()
                .map(|m| model.species[m.1 as usize].radius)
                .collect(),
            kin: mobile
                .iter()
                .map(|m| Kin {
                    x: m.2,
                    v: m.3,
                    w: m.4,
                })
                .collect(),
            f: vec![DVec3::ZERO; n],
            t: vec![DVec3::ZERO; n],
            x_ref: mobile.iter().map(|m| m.2).collect(),
            n_small,
            glued: GluedSet {
                id: glued.iter().map(|g| g.0).collect(),
                species: glued.iter().map(|g| g.1).collect(),
                radius: glued
                    .iter()
                    .map(|g| model.species[g.1 as usize].radius)
                    .collect(),
                x: glued.iter().map(|g| g.2).collect(),
            },
            slot_of_id: vec![],
            image: vec![[0; 3]; n],
        };
        st.update_slots();
        st
    }

    /// Write positions (wrapped into the box), velocities, spins and forces back to the
    /// World's components.
    pub fn write_back(&self, world: &mut World, lx: f64, lz: f64) {
        for (id, x, v, w, f) in world
            .query_mut::<(
                &ParticleId,
                &mut Position,
                &mut Velocity,
                &mut AngularVelocity,
                &mut Force,
            )>()
            .without::<&Glued>()
        {
            let s = self.slot_of_id[id.0 as usize] as usize;
            x.0 = wrap_point(self.kin[s].x, lx, lz);
            v.0 = self.kin[s].v;
            w.0 = self.kin[s].w;
            f.0 = self.f[s];
        }
    }
}
