//! Building a coarse-graining frame from the running simulation: particles wrapped into the
//! box, glued spheres (static, no kinetic part), the intruder (contacts count, kinetic part
//! does not: the paper's T is over bed particles), and the contact records of the last
//! diagnostic force evaluation.

use super::coarse_grain::{CgContact, CgFrame, CgParticle};
use crate::sim::Sim;
use crate::state::wrap_point;
use glam::DVec3;

/// The frame of the current step (the last force evaluation must have been diagnostic).
pub fn frame_of(sim: &Sim) -> CgFrame {
    let st = &sim.state;
    let m = &sim.model;
    let intruder = sim.tethers.first().map(|t| t.id);
    let mut f = CgFrame {
        lx: m.lx,
        lz: m.lz,
        ..Default::default()
    };
    f.particles.reserve(st.n() + st.glued.len());
    for a in 0..st.n() {
        let sp = &m.species[st.species[a] as usize];
        f.particles.push(CgParticle {
            x: wrap_point(st.kin[a].x, m.lx, m.lz),
            radius: st.radius[a],
            mass: sp.mass,
            v: st.kin[a].v,
            kinetic: Some(st.id[a]) != intruder,
        });
    }
    for g in 0..st.glued.len() {
        f.particles.push(CgParticle {
            x: wrap_point(st.glued.x[g], m.lx, m.lz),
            radius: st.glued.radius[g],
            mass: m.species[st.glued.species[g] as usize].mass,
            v: DVec3::ZERO,
            kinetic: false,
        });
    }
    for r in sim.forces.records() {
        f.contacts.push(CgContact {
            a: wrap_point(st.kin[r.a as usize].x, m.lx, m.lz),
            r: r.r,
            f: r.f,
        });
    }
    f.prepare();
    f
}
