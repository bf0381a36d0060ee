//! The tether system: a virtual spring on the intruder's height,
//! F_s = −k_s (y − y0) e_y [N], k_s [N/m], y0 [m]. x, z and the rotation stay free.
//! Only scenes with a `Tether` entity build this system.

use crate::state::State;

/// One tethered particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TetherSpec {
    pub id: u32,
    pub k_s: f64,
    pub y0: f64,
}

/// Add the spring forces; returns the spring force F_s,y [N] and the height [m] of the first
/// tethered particle.
pub fn apply(st: &mut State, tethers: &[TetherSpec]) -> (f64, f64) {
    let mut first = (0.0, 0.0);
    for (k, t) in tethers.iter().enumerate() {
        let s = st.slot_of_id[t.id as usize] as usize;
        let fs = -t.k_s * (st.kin[s].x.y - t.y0);
        st.f[s].y += fs;
        if k == 0 {
            first = (fs, st.kin[s].x.y);
        }
    }
    first
}
