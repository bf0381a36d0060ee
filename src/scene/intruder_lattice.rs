//! The intruder lattice: N = nx·nz identical tethered intruders at one height y0, so that one
//! run yields N lift series (docs/statistics.md, "The intruder lattice").
//!
//! Centres: x_i = x0 + (i − (nx − 1)/2) l_x/nx, z_k = z0 + (k − (nz − 1)/2) l_z/nz, y = y0, for
//! i < nx, k < nz, ordered x fastest; (x0, z0) is the scene's `x`, `z` (default the box centre),
//! so a 1 × 1 lattice is the single intruder. The intruders are free in x and z (z too unless a
//! lane spring `k_z` holds it), so they drift
//! relative to each other: [`min_surface_gap`] is the smallest periodic surface-to-surface
//! distance |Δx| − d_I over all pairs (minimum image), which the run records and the lift
//! evaluation checks against 2 d_p.

use crate::scene::schema::Intruder;
use glam::DVec3;

/// The least initial surface gap between lattice neighbours, in bed diameters, that a scene
/// may ask for (also the gap below which a run is invalid).
pub const MIN_GAP_DP: f64 = 2.0;

/// (nx, nz) of an intruder (1 × 1 without a lattice).
pub fn shape(i: &Intruder) -> (u32, u32) {
    i.lattice.map_or((1, 1), |l| (l.nx, l.nz))
}

/// The number of intruders.
pub fn count(i: &Intruder) -> usize {
    let (nx, nz) = shape(i);
    nx as usize * nz as usize
}

/// The initial centres [m], x fastest.
pub fn centres(i: &Intruder, lx: f64, lz: f64) -> Vec<DVec3> {
    let (nx, nz) = shape(i);
    let (x0, z0) = (i.x.unwrap_or(0.5 * lx), i.z.unwrap_or(0.5 * lz));
    let (ax, az) = (lx / nx as f64, lz / nz as f64);
    let mut out = Vec::with_capacity(count(i));
    for k in 0..nz {
        for j in 0..nx {
            out.push(DVec3::new(
                x0 + (j as f64 - 0.5 * (nx as f64 - 1.0)) * ax,
                i.y0,
                z0 + (k as f64 - 0.5 * (nz as f64 - 1.0)) * az,
            ));
        }
    }
    out
}

/// The initial surface gaps along x and z [m] (`None` along an axis with one intruder): the
/// spacing l/n less d_I.
pub fn initial_gaps(i: &Intruder, lx: f64, lz: f64) -> (Option<f64>, Option<f64>) {
    let (nx, nz) = shape(i);
    let gap = |l: f64, n: u32| (n > 1).then(|| l / n as f64 - i.diameter);
    (gap(lx, nx), gap(lz, nz))
}

/// The smallest surface gap |Δx| − (r_a + r_b) over all pairs of `spheres` (centre, radius),
/// with the minimum image in the periodic x and z [m]; `None` for fewer than two.
pub fn min_surface_gap(spheres: &[(DVec3, f64)], lx: f64, lz: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    for (a, &(xa, ra)) in spheres.iter().enumerate() {
        for &(xb, rb) in &spheres[a + 1..] {
            let mut d = xb - xa;
            d.x -= lx * (d.x / lx).round();
            d.z -= lz * (d.z / lz).round();
            let g = d.length() - ra - rb;
            best = Some(best.map_or(g, |b: f64| b.min(g)));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::schema::IntruderLattice;

    fn intruder(nx: u32, nz: u32) -> Intruder {
        Intruder {
            diameter: 0.01,
            density: 2500.0,
            y0: 0.1,
            k_s: 80.0,
            x: None,
            z: None,
            lattice: Some(IntruderLattice { nx, nz }),
            k_z: None,
        }
    }

    #[test]
    fn a_one_by_one_lattice_is_the_single_intruder() {
        let mut i = intruder(1, 1);
        let c = centres(&i, 0.1, 0.08);
        i.lattice = None;
        assert_eq!(c, centres(&i, 0.1, 0.08));
        assert_eq!(c, vec![DVec3::new(0.05, 0.1, 0.04)]);
        assert_eq!(initial_gaps(&i, 0.1, 0.08), (None, None));
    }

    /// Every centre sits in its own cell, the lattice is centred on the box centre, and the
    /// nearest periodic neighbour of every intruder is one spacing away.
    #[test]
    fn lattice_sites_are_evenly_spaced_in_the_periodic_box() {
        let (lx, lz) = (0.1, 0.1);
        let i = intruder(2, 3);
        let c = centres(&i, lx, lz);
        assert_eq!(c.len(), 6);
        let mean = c.iter().copied().sum::<DVec3>() / c.len() as f64;
        assert!((mean - DVec3::new(0.05, 0.1, 0.05)).length() < 1e-15);
        assert!((c[1].x - c[0].x - lx / 2.0).abs() < 1e-15, "x fastest");
        assert!((c[2].z - c[0].z - lz / 3.0).abs() < 1e-15);
        let spheres: Vec<(DVec3, f64)> = c.iter().map(|&x| (x, 0.005)).collect();
        let g = min_surface_gap(&spheres, lx, lz).unwrap();
        assert!((g - (lz / 3.0 - 0.01)).abs() < 1e-12, "{g}");
        assert_eq!(
            initial_gaps(&i, lx, lz),
            (Some(0.04), Some(lz / 3.0 - 0.01))
        );
    }

    #[test]
    fn the_gap_uses_the_minimum_image() {
        // two spheres near opposite x faces are neighbours through the boundary
        let s = [
            (DVec3::new(0.001, 0.1, 0.05), 0.005),
            (DVec3::new(0.099, 0.1, 0.05), 0.005),
        ];
        let g = min_surface_gap(&s, 0.1, 0.1).unwrap();
        assert!(
            (g - (0.002 - 0.01)).abs() < 1e-12,
            "overlapping through the boundary: {g}"
        );
        assert_eq!(min_surface_gap(&s[..1], 0.1, 0.1), None);
    }
}
