//! Gravity: starts the force evaluation with F = m g and τ = 0 for every mobile particle.
//! g = |g| (sin θ, −cos θ, 0) in the chute frame (θ from the scene; the settling phase may
//! use another θ).

use crate::scene::resolve::Model;
use crate::state::State;
use glam::DVec3;
use rayon::prelude::*;

/// Set f = m g, τ = 0.
pub fn apply(st: &mut State, model: &Model, g: DVec3) {
    let mass = &model.sp_mass;
    let body = |((f, t), s): ((&mut DVec3, &mut DVec3), &u8)| {
        *f = g * mass[*s as usize];
        *t = DVec3::ZERO;
    };
    if crate::systems::parallel_pass(st.n()) {
        st.f.par_iter_mut()
            .zip(st.t.par_iter_mut())
            .zip(st.species.par_iter())
            .with_min_len(4096)
            .for_each(body);
    } else {
        st.f.iter_mut()
            .zip(st.t.iter_mut())
            .zip(st.species.iter())
            .for_each(body);
    }
}
