//! Gravity: starts the force evaluation with F = m g and τ = 0 for every mobile particle.
//! g = |g| (sin θ, −cos θ, 0) in the chute frame (θ from the scene; the settling phase may
//! use another θ).

use crate::scene::resolve::Model;
use crate::state::State;
use crate::team::{self, SharedMut};
use glam::DVec3;

/// Set f = m g, τ = 0 (on the thread team for large beds; per particle, so the bits do not
/// depend on it).
pub fn apply(st: &mut State, model: &Model, g: DVec3) {
    let mass = &model.sp_mass;
    let n = st.n();
    // the raw slices below cover 0..n of each array
    assert!(st.f.len() == n && st.t.len() == n && st.species.len() == n);
    let species = &st.species;
    let (fp, tp) = (SharedMut::new(&mut st.f), SharedMut::new(&mut st.t));
    team::run_if(crate::systems::parallel_pass(n), &|tid, m| {
        let r = team::share(tid, m, n);
        // SAFETY: the threads' shares are disjoint ranges of f and t, which outlive the pass.
        let (f, t) = unsafe { (fp.slice(r.start, r.end), tp.slice(r.start, r.end)) };
        for ((f, t), s) in f.iter_mut().zip(t.iter_mut()).zip(&species[r]) {
            *f = g * mass[*s as usize];
            *t = DVec3::ZERO;
        }
    });
}
