//! The tether system: a virtual spring on the intruder's height,
//! F_s = −k_s (y − y0) e_y [N], k_s [N/m], y0 [m]; x and the rotation stay free, and so does
//! z unless the scene asks for a lane spring, F_z = −k_z (z − z0) e_z [N] with z − z0 taken
//! as its minimum image in the periodic box (|z − z0| ≤ l_z/2), k_z [N/m], z0 the z of the
//! insertion. Only scenes with a `Tether` entity build this system.

use crate::state::State;

/// One tethered particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TetherSpec {
    pub id: u32,
    pub k_s: f64,
    pub y0: f64,
    /// Lane spring constant [N/m]; 0 leaves z free (no force is added at all).
    pub k_z: f64,
    /// Lane position [m].
    pub z0: f64,
    /// Box period in z [m], for the minimum image of z − z0.
    pub lz: f64,
}

impl TetherSpec {
    /// The lane offset z − z0 [m] of the tethered particle at z [m], as its minimum image
    /// (|z − z0| ≤ l_z/2).
    pub fn lane_offset(&self, z: f64) -> f64 {
        let dz = z - self.z0;
        dz - self.lz * (dz / self.lz).round()
    }

    /// The lane spring's force F_z = −k_z (z − z0) [N] on the tethered particle at z [m].
    pub fn lane_force(&self, z: f64) -> f64 {
        -self.k_z * self.lane_offset(z)
    }
}

/// Add the spring forces; fills `each` with (F_s,y [N], y [m]) of every tether in order and
/// returns those of the first.
pub fn apply(st: &mut State, tethers: &[TetherSpec], each: &mut Vec<(f64, f64)>) -> (f64, f64) {
    each.clear();
    for t in tethers {
        let s = st.slot_of_id[t.id as usize] as usize;
        let fs = -t.k_s * (st.kin[s].x.y - t.y0);
        st.f[s].y += fs;
        if t.k_z > 0.0 {
            st.f[s].z += t.lane_force(st.kin[s].x.z);
        }
        each.push((fs, st.kin[s].x.y));
    }
    each.first().copied().unwrap_or((0.0, 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lane(k_z: f64, z0: f64) -> TetherSpec {
        TetherSpec {
            id: 0,
            k_s: 80.0,
            y0: 0.1,
            k_z,
            z0,
            lz: 0.1,
        }
    }

    #[test]
    fn the_lane_force_is_hookean_in_the_minimum_image() {
        let t = lane(80.0, 0.01);
        // inside the box: −k_z (z − z0)
        assert!((t.lane_force(0.03) - (-80.0 * 0.02)).abs() < 1e-12);
        assert!((t.lane_force(0.0) - (-80.0 * -0.01)).abs() < 1e-12);
        // across the boundary: z = 0.095 is 0.015 below z0 = 0.01 through z = 0 (l_z = 0.1)
        assert!((t.lane_force(0.095) - (80.0 * 0.015)).abs() < 1e-12);
        // a whole period away is the same place
        assert!((t.lane_force(0.13) - t.lane_force(0.03)).abs() < 1e-12);
        // never more than k_z l_z / 2 in magnitude
        for k in 0..1000 {
            let z = -0.2 + k as f64 * 4e-4;
            assert!(t.lane_force(z).abs() <= 80.0 * 0.05 + 1e-12);
        }
    }
}
