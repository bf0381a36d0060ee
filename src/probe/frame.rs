//! Building a coarse-graining frame from the running simulation: particles wrapped into the
//! box, glued spheres (static, no kinetic part), the intruder (contacts count, kinetic part
//! does not: the paper's T is over bed particles), and the contact records of the last
//! diagnostic force evaluation. Every particle and contact carries its ids, so that a probe
//! can tell the contacts of its focus particle (an intruder) from the others.

use super::coarse_grain::{CgContact, CgFrame, CgParticle, NO_ID};
use crate::sim::Sim;
use crate::state::wrap_point;
use crate::systems::contact_pass::forces::PartnerKind;
use glam::DVec3;

/// The frame of the current step (the last force evaluation must have been diagnostic).
pub fn frame_of(sim: &Sim) -> CgFrame {
    let st = &sim.state;
    let m = &sim.model;
    // the tethered intruders' kinetic part does not count (one, or a lattice's few)
    let tethered = |id: u32| sim.tethers.iter().any(|t| t.id == id);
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
            kinetic: !tethered(st.id[a]),
        });
        f.particle_id.push(st.id[a]);
    }
    for g in 0..st.glued.len() {
        f.particles.push(CgParticle {
            x: wrap_point(st.glued.x[g], m.lx, m.lz),
            radius: st.glued.radius[g],
            mass: m.species[st.glued.species[g] as usize].mass,
            v: DVec3::ZERO,
            kinetic: false,
        });
        f.particle_id.push(NO_ID);
    }
    for r in sim.forces.records() {
        f.contacts.push(CgContact {
            a: wrap_point(st.kin[r.a as usize].x, m.lx, m.lz),
            r: r.r,
            f: r.f,
        });
        let b = match r.kind {
            PartnerKind::Mobile => st.id[r.b as usize],
            _ => NO_ID,
        };
        f.contact_ids.push([st.id[r.a as usize], b]);
    }
    f.prepare();
    f
}
