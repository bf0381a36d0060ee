//! An intruder's solid fraction in van der Vaart's sense, φ_I = V_I / Ṽ_I, Ṽ_I the volume of
//! its radical Voronoi cell among the bed, glued base particles and the other intruders
//! (`voronoi.rs`), in a box periodic in x and z and bounded by y = 0 and the highest top.
//! Used on a run's final state (`lift`) and as the run's series `phi_i.csv` (one sample per
//! four point-probe samples, `app/run/observers/intruder_cell.rs`), which gives φ_I its SE.

use super::models::volume;
use super::voronoi::{Bounds, Site, radical_cell_volume_near};
use crate::scene::resolve::Model;
use crate::state::{State, wrap_point};

/// The sites of every sphere of the state (mobile, wrapped into the box, then glued).
pub fn sites(st: &State, model: &Model) -> (Vec<Site>, Bounds) {
    let mut s: Vec<Site> = (0..st.n())
        .map(|a| Site {
            x: wrap_point(st.kin[a].x, model.lx, model.lz),
            r: st.radius[a],
        })
        .collect();
    s.extend((0..st.glued.len()).map(|g| Site {
        x: st.glued.x[g],
        r: st.glued.radius[g],
    }));
    let top = s.iter().map(|x| x.x.y + x.r).fold(0.0, f64::max);
    let b = Bounds {
        lo: glam::DVec3::ZERO,
        hi: glam::DVec3::new(model.lx, top, model.lz),
        periodic: [true, false, true],
    };
    (s, b)
}

/// φ_I of the mobile particle in `slot` (from the sites within 4 (r_I + r_max), exact by
/// the local cell's own check, else from all sites).
pub fn phi_i(sites: &[Site], b: &Bounds, slot: usize) -> f64 {
    let r = sites[slot].r;
    let r_max = sites.iter().map(|s| s.r).fold(0.0, f64::max);
    volume(2.0 * r) / radical_cell_volume_near(slot, sites, b, 4.0 * (r + r_max))
}
