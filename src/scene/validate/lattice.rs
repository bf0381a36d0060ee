//! The intruder lattice: nx × nz intruders at y0, each count within 1..=16, spaced so that
//! neighbouring intruders start at least `MIN_GAP_DP` bed diameters apart surface to surface
//! (periodic minimum image).

use super::checker::Checker;
use crate::scene::schema::*;

/// The intruder lattice: 1 to 16 intruders along each axis, spaced so that neighbours start at
/// least [`MIN_GAP_DP`] bed diameters apart (surface to surface).
pub(super) fn intruder_lattice(c: &mut Checker, scene: &Scene, intr: &Intruder, d_p: f64) {
    use crate::scene::intruder_lattice::{MIN_GAP_DP, initial_gaps};
    let Some(l) = intr.lattice else { return };
    for (k, n) in [("nx", l.nx), ("nz", l.nz)] {
        if !(1..=16).contains(&n) {
            c.err(
                &["intruder", "lattice", k],
                format!("the lattice needs 1 to 16 intruders along each axis, found {k} = {n}"),
                None,
            );
            return;
        }
    }
    let (gx, gz) = initial_gaps(intr, scene.domain.lx, scene.domain.lz);
    for (k, g, len, n) in [
        ("nx", gx, scene.domain.lx, l.nx),
        ("nz", gz, scene.domain.lz, l.nz),
    ] {
        if let Some(g) = g
            && g < MIN_GAP_DP * d_p
        {
            let most = ((len / (intr.diameter + MIN_GAP_DP * d_p)).floor() as u32).max(1);
            c.err(
                &["intruder", "lattice", k],
                format!(
                    "{n} intruders of {} m along a box of {len} m leave a surface gap of {g:.4} m, under {MIN_GAP_DP} d_p = {:.4} m",
                    intr.diameter,
                    MIN_GAP_DP * d_p
                ),
                Some(format!("use {k} ≤ {most}, or a wider box")),
            );
        }
    }
}
