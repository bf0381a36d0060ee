//! Warm-up reuse: start a scene from another run's developed state, inserting the scene's
//! intruder if the state has none (paper protocol: the intruder is placed at y0 in the flow).
//!
//! Bed particles that the intruder would overlap (closer than r_I + r_p + 0.05 d_p, periodic
//! images included) are moved to the free surface — onto a square lattice one diameter above
//! the highest particle, with the mean velocity of the top 2 d_p of the bed — so the bed keeps
//! its particle count. Their contact histories are dropped. The intruder starts with the mean
//! velocity of the particles it displaced and no spin. The flow then needs to re-equilibrate
//! (the lift experiment discards a transient; see `lift`).

use crate::scene::resolve::Model;
use crate::state::{State, wrap_point};
use glam::DVec3;

/// What an insertion did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Insertion {
    /// Ids of the bed particles moved to the surface.
    pub moved: Vec<u32>,
    /// Height of the lattice they were moved to [m].
    pub surface_y: f64,
}

/// Insert a mobile sphere of species `species` with id `id` at `centre` into `st` (positions
/// wrapped), moving overlapped particles to the surface. Histories involving moved particles
/// are removed from `history`.
pub fn insert_intruder(
    st: &mut State,
    history: &mut Vec<(u32, u32, DVec3)>,
    model: &Model,
    species: usize,
    id: u32,
    centre: DVec3,
) -> Insertion {
    let (lx, lz) = (model.lx, model.lz);
    let c = wrap_point(centre, lx, lz);
    let r_i = model.species[species].radius;
    let d = model.d_ref;
    let mut moved = vec![];
    let mut v_sum = DVec3::ZERO;
    for a in 0..st.n() {
        let mut dx = st.kin[a].x - c;
        dx.x -= lx * (dx.x / lx).round();
        dx.z -= lz * (dx.z / lz).round();
        if dx.length() < r_i + st.radius[a] + 0.05 * d {
            moved.push(a);
            v_sum += st.kin[a].v;
        }
    }
    let top = (0..st.n())
        .map(|a| st.kin[a].x.y + st.radius[a])
        .fold(f64::NEG_INFINITY, f64::max);
    let (mut vt, mut nt) = (DVec3::ZERO, 0usize);
    for a in 0..st.n() {
        if st.kin[a].x.y > top - 2.0 * d {
            vt += st.kin[a].v;
            nt += 1;
        }
    }
    let v_top = if nt > 0 { vt / nt as f64 } else { DVec3::ZERO };
    // a square lattice of spacing 1.1 d above the surface
    let a = 1.1 * d;
    let nx = ((lx / a).floor() as usize).max(1);
    let nz = ((lz / a).floor() as usize).max(1);
    let surface_y = top + d;
    for (k, &slot) in moved.iter().enumerate() {
        let layer = k / (nx * nz);
        let cell = k % (nx * nz);
        st.kin[slot].x = DVec3::new(
            (cell % nx) as f64 * lx / nx as f64 + 0.5 * a,
            surface_y + layer as f64 * a,
            (cell / nx) as f64 * lz / nz as f64 + 0.5 * a,
        );
        st.kin[slot].v = v_top;
        st.kin[slot].w = DVec3::ZERO;
    }
    let moved_ids: Vec<u32> = moved.iter().map(|&s| st.id[s]).collect();
    history.retain(|(o, p, _)| !moved_ids.contains(o) && !moved_ids.contains(p));
    let v_i = if moved.is_empty() {
        DVec3::ZERO
    } else {
        v_sum / moved.len() as f64
    };
    // the new particle: small ones go before the large ones
    let large = State::is_large(model, species);
    let at = if large { st.n() } else { st.n_small };
    st.ensure_image();
    st.image.insert(at, [0; 3]);
    st.id.insert(at, id);
    st.species.insert(at, species as u8);
    st.radius.insert(at, r_i);
    st.kin.insert(
        at,
        crate::state::Kin {
            x: c,
            v: v_i,
            w: DVec3::ZERO,
        },
    );
    st.f.insert(at, DVec3::ZERO);
    st.t.insert(at, DVec3::ZERO);
    st.x_ref.insert(at, c);
    if !large {
        st.n_small += 1;
    }
    st.update_slots();
    Insertion {
        moved: moved_ids,
        surface_y,
    }
}
