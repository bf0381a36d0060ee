//! Velocity Verlet for translation and rotation (spheres: no gyroscopic term), split in the
//! two halves the schedule runs around the force evaluation:
//!
//! 1. [`kick_drift`]: v ← v + (F/m) dt/2, ω ← ω + (τ/I) dt/2, x ← x + v dt
//! 2. (forces at the new positions, with the half-step velocities)
//! 3. [`kick`]: v ← v + (F/m) dt/2, ω ← ω + (τ/I) dt/2
//!
//! I = 2/5 m r². The synchronized variant differs only in the contact kinematics (see
//! [`crate::systems::contact::kernel`]); the update order here is the same for both.
//! Glued spheres are not in these arrays and are never integrated.

use crate::scene::resolve::Model;
use crate::state::State;
use glam::DVec3;
use rayon::prelude::*;

/// (x, v, ω), (F, τ), species of one particle, as zipped by the kick–drift loop.
type KickDriftItem<'a> = (
    (
        ((&'a mut DVec3, &'a mut DVec3), &'a mut DVec3),
        (&'a DVec3, &'a DVec3),
    ),
    &'a u8,
);
/// (v, ω), (F, τ), species of one particle, as zipped by the kick loop.
type KickItem<'a> = (
    ((&'a mut DVec3, &'a mut DVec3), (&'a DVec3, &'a DVec3)),
    &'a u8,
);

fn per_species(model: &Model) -> (&[f64], &[f64]) {
    (&model.sp_inv_mass, &model.sp_inv_inertia)
}

/// First half kick and drift.
pub fn kick_drift(st: &mut State, model: &Model) {
    let (im, ii) = per_species(model);
    let h = 0.5 * model.dt;
    let dt = model.dt;
    let body = |((((x, v), w), (f, t)), s): KickDriftItem| {
        let s = *s as usize;
        *v += *f * (im[s] * h);
        *w += *t * (ii[s] * h);
        *x += *v * dt;
    };
    if crate::systems::parallel_pass(st.n()) {
        st.x.par_iter_mut()
            .zip(st.v.par_iter_mut())
            .zip(st.w.par_iter_mut())
            .zip(st.f.par_iter().zip(st.t.par_iter()))
            .zip(st.species.par_iter())
            .with_min_len(4096)
            .for_each(body);
    } else {
        st.x.iter_mut()
            .zip(st.v.iter_mut())
            .zip(st.w.iter_mut())
            .zip(st.f.iter().zip(st.t.iter()))
            .zip(st.species.iter())
            .for_each(body);
    }
}

/// Second half kick.
pub fn kick(st: &mut State, model: &Model) {
    let (im, ii) = per_species(model);
    let h = 0.5 * model.dt;
    let body = |(((v, w), (f, t)), s): KickItem| {
        let s = *s as usize;
        *v += *f * (im[s] * h);
        *w += *t * (ii[s] * h);
    };
    if crate::systems::parallel_pass(st.n()) {
        st.v.par_iter_mut()
            .zip(st.w.par_iter_mut())
            .zip(st.f.par_iter().zip(st.t.par_iter()))
            .zip(st.species.par_iter())
            .with_min_len(4096)
            .for_each(body);
    } else {
        st.v.iter_mut()
            .zip(st.w.iter_mut())
            .zip(st.f.iter().zip(st.t.iter()))
            .zip(st.species.iter())
            .for_each(body);
    }
}
