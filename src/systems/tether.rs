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

/// Add the spring forces; fills `each` with (F_s,y [N], y [m]) of every tether in order and
/// returns those of the first.
pub fn apply(st: &mut State, tethers: &[TetherSpec], each: &mut Vec<(f64, f64)>) -> (f64, f64) {
    each.clear();
    for t in tethers {
        let s = st.slot_of_id[t.id as usize] as usize;
        let fs = -t.k_s * (st.kin[s].x.y - t.y0);
        st.f[s].y += fs;
        each.push((fs, st.kin[s].x.y));
    }
    each.first().copied().unwrap_or((0.0, 0.0))
}
