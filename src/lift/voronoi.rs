//! The radical (power, Laguerre) Voronoi cell of one sphere among its neighbours, for van der
//! Vaart's intruder solid fraction φ_I = V_I / Ṽ_I.
//!
//! The radical cell of sphere i (centre c_i, radius r_i) is
//! { x : |x − c_i|² − r_i² ≤ |x − c_j|² − r_j² for all j }, i.e. the intersection of the
//! half-spaces p·n_j ≤ h_j with p = x − c_i, d_j = c_j − c_i, n_j = d_j/|d_j| and
//! h_j = (|d_j|² + r_i² − r_j²) / (2|d_j|). It is computed by clipping a box around c_i with
//! the neighbours' planes in order of distance (periodic images by minimum image), stopping
//! once no farther neighbour can reach the cell: a neighbour at distance |d| with radius
//! ≤ r_max cannot cut a cell whose farthest vertex lies at ρ if |d| > ρ + sqrt(ρ² + r_max²).
//! The volume follows from fan triangulation of the (convex) faces.

use glam::DVec3;

/// A sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Site {
    pub x: DVec3,
    pub r: f64,
}

/// The box: bounds and which directions are periodic (a periodic length is hi − lo).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub lo: DVec3,
    pub hi: DVec3,
    pub periodic: [bool; 3],
}

type Face = Vec<DVec3>;

/// Clip a convex polyhedron (faces as vertex loops, relative to the site) by p·n ≤ h.
fn clip(faces: Vec<Face>, n: DVec3, h: f64) -> Vec<Face> {
    let eps = 1e-14 * (1.0 + h.abs());
    // nothing strictly outside: the plane does not cut (it may touch a face or a vertex)
    if faces.iter().flatten().all(|p| p.dot(n) - h <= eps) {
        return faces;
    }
    let mut out: Vec<Face> = Vec::with_capacity(faces.len() + 1);
    let mut cap: Vec<DVec3> = Vec::new();
    for f in faces {
        let mut g: Face = Vec::with_capacity(f.len() + 2);
        for k in 0..f.len() {
            let (a, b) = (f[k], f[(k + 1) % f.len()]);
            let (da, db) = (a.dot(n) - h, b.dot(n) - h);
            if da <= eps {
                g.push(a);
            }
            if (da < -eps && db > eps) || (da > eps && db < -eps) {
                let p = a + (b - a) * (da / (da - db));
                g.push(p);
                cap.push(p);
            } else if da.abs() <= eps {
                cap.push(a);
            }
        }
        if g.len() >= 3 {
            out.push(g);
        }
    }
    // the new face: the crossing points, ordered around their centroid
    if cap.len() >= 3 {
        let c = cap.iter().copied().sum::<DVec3>() / cap.len() as f64;
        let u = (cap
            .iter()
            .map(|p| *p - c)
            .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
            .unwrap_or(DVec3::X))
        .normalize_or_zero();
        let v = n.cross(u);
        cap.sort_by(|a, b| {
            let (pa, pb) = (*a - c, *b - c);
            pa.dot(v)
                .atan2(pa.dot(u))
                .total_cmp(&pb.dot(v).atan2(pb.dot(u)))
        });
        cap.dedup_by(|a, b| (*a - *b).length_squared() < 1e-24 * (1.0 + a.length_squared()));
        if cap.len() >= 3 {
            out.push(cap);
        }
    }
    out
}

fn volume(faces: &[Face]) -> f64 {
    let verts: Vec<DVec3> = faces.iter().flatten().copied().collect();
    if verts.is_empty() {
        return 0.0;
    }
    let o = verts.iter().copied().sum::<DVec3>() / verts.len() as f64;
    let mut v = 0.0;
    for f in faces {
        for k in 1..f.len().saturating_sub(1) {
            v += ((f[0] - o).dot((f[k] - o).cross(f[k + 1] - o))).abs() / 6.0;
        }
    }
    v
}

fn box_faces(lo: DVec3, hi: DVec3) -> Vec<Face> {
    let c = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let (a, b) = (lo, hi);
    vec![
        vec![
            c(a.x, a.y, a.z),
            c(a.x, b.y, a.z),
            c(b.x, b.y, a.z),
            c(b.x, a.y, a.z),
        ],
        vec![
            c(a.x, a.y, b.z),
            c(b.x, a.y, b.z),
            c(b.x, b.y, b.z),
            c(a.x, b.y, b.z),
        ],
        vec![
            c(a.x, a.y, a.z),
            c(a.x, a.y, b.z),
            c(a.x, b.y, b.z),
            c(a.x, b.y, a.z),
        ],
        vec![
            c(b.x, a.y, a.z),
            c(b.x, b.y, a.z),
            c(b.x, b.y, b.z),
            c(b.x, a.y, b.z),
        ],
        vec![
            c(a.x, a.y, a.z),
            c(b.x, a.y, a.z),
            c(b.x, a.y, b.z),
            c(a.x, a.y, b.z),
        ],
        vec![
            c(a.x, b.y, a.z),
            c(a.x, b.y, b.z),
            c(b.x, b.y, b.z),
            c(b.x, b.y, a.z),
        ],
    ]
}

/// Volume of the radical Voronoi cell of `sites[i]` [m³].
pub fn radical_cell_volume(i: usize, sites: &[Site], b: &Bounds) -> f64 {
    let r_max = sites.iter().map(|s| s.r).fold(0.0, f64::max);
    cell(i, sites, b, r_max).0
}

/// [`radical_cell_volume`] from the sites within `cutoff` of `sites[i]` (minimum image)
/// only, which is exact when the cell's farthest vertex ρ has ρ + sqrt(ρ² + r_max²) <
/// `cutoff` (r_max over all sites: the stopping rule above, so no site beyond the cutoff
/// can cut the cell); otherwise it falls back to every site.
pub fn radical_cell_volume_near(i: usize, sites: &[Site], b: &Bounds, cutoff: f64) -> f64 {
    let r_max = sites.iter().map(|s| s.r).fold(0.0, f64::max);
    let len = b.hi - b.lo;
    let ci = sites[i].x;
    let near = |s: &Site| {
        let mut d = s.x - ci;
        for k in 0..3 {
            if b.periodic[k] {
                d[k] -= len[k] * (d[k] / len[k]).round();
            }
        }
        d.length() < cutoff
    };
    let mut local: Vec<Site> = vec![sites[i]];
    local.extend(
        sites
            .iter()
            .enumerate()
            .filter(|&(j, s)| j != i && near(s))
            .map(|(_, s)| *s),
    );
    let (v, rho) = cell(0, &local, b, r_max);
    if rho + (rho * rho + r_max * r_max).sqrt() < cutoff {
        v
    } else {
        cell(i, sites, b, r_max).0
    }
}

/// The radical cell's volume [m³] and the distance of its farthest vertex from the site [m].
fn cell(i: usize, sites: &[Site], b: &Bounds, r_max: f64) -> (f64, f64) {
    let ci = sites[i].x;
    let ri = sites[i].r;
    let len = b.hi - b.lo;
    let l = [len.x, len.y, len.z];
    // the starting box: half a period in periodic directions, the domain bounds otherwise
    let mut lo = DVec3::ZERO;
    let mut hi = DVec3::ZERO;
    for k in 0..3 {
        let (clo, chi) = if b.periodic[k] {
            (-0.5 * l[k], 0.5 * l[k])
        } else {
            (b.lo[k] - ci[k], b.hi[k] - ci[k])
        };
        lo[k] = clo;
        hi[k] = chi;
    }
    let mut faces = box_faces(lo, hi);
    // neighbours and their periodic images (own images included), nearest first
    let shifts: Vec<DVec3> = {
        let r = |k: usize| if b.periodic[k] { -1i32..=1 } else { 0..=0 };
        let mut v = vec![];
        for sx in r(0) {
            for sy in r(1) {
                for sz in r(2) {
                    v.push(DVec3::new(
                        sx as f64 * l[0],
                        sy as f64 * l[1],
                        sz as f64 * l[2],
                    ));
                }
            }
        }
        v
    };
    let mut nb: Vec<(f64, DVec3, f64)> = Vec::new();
    for (j, s) in sites.iter().enumerate() {
        let mut d0 = s.x - ci;
        for k in 0..3 {
            if b.periodic[k] {
                d0[k] -= l[k] * (d0[k] / l[k]).round();
            }
        }
        for sh in &shifts {
            let d = d0 + *sh;
            if j == i && d == DVec3::ZERO {
                continue;
            }
            nb.push((d.length(), d, s.r));
        }
    }
    nb.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut rho = faces
        .iter()
        .flatten()
        .map(|p| p.length())
        .fold(0.0, f64::max);
    for (dist, d, rj) in nb {
        if dist > rho + (rho * rho + r_max * r_max).sqrt() {
            break;
        }
        if dist == 0.0 {
            continue;
        }
        let n = d / dist;
        let h = (dist * dist + ri * ri - rj * rj) / (2.0 * dist);
        if h >= rho {
            continue;
        }
        faces = clip(faces, n, h);
        rho = faces
            .iter()
            .flatten()
            .map(|p| p.length())
            .fold(0.0, f64::max);
    }
    (volume(&faces), rho)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lone_site_owns_its_periodic_box() {
        let b = Bounds {
            lo: DVec3::ZERO,
            hi: DVec3::new(1.0, 2.0, 3.0),
            periodic: [true; 3],
        };
        let v = radical_cell_volume(
            0,
            &[Site {
                x: DVec3::new(0.3, 0.4, 0.5),
                r: 0.1,
            }],
            &b,
        );
        assert!((v - 6.0).abs() < 1e-12);
    }

    #[test]
    fn two_sites_split_the_box_by_the_radical_plane() {
        // sites at x = 0.25 and 0.75 in a unit periodic box: with equal radii each owns half;
        // with radii 0.2 and 0.1 the planes move by (r_i² − r_j²)/(2 |d|) = 0.03
        let b = Bounds {
            lo: DVec3::ZERO,
            hi: DVec3::ONE,
            periodic: [true; 3],
        };
        let s = [
            Site {
                x: DVec3::new(0.25, 0.5, 0.5),
                r: 0.2,
            },
            Site {
                x: DVec3::new(0.75, 0.5, 0.5),
                r: 0.1,
            },
        ];
        let v = radical_cell_volume(0, &s, &b);
        assert!((v - (0.5 + 2.0 * 0.03)).abs() < 1e-12, "{v}");
    }

    #[test]
    fn the_local_cell_is_the_full_cell() {
        // a jittered 6 × 6 × 6 lattice (spacing 1, radii 0.3–0.45) periodic in x, z: the cell
        // from the sites within the cutoff equals the cell from all sites, and a cutoff too
        // small to prove it falls back to all sites
        let b = Bounds {
            lo: DVec3::ZERO,
            hi: DVec3::splat(6.0),
            periodic: [true, false, true],
        };
        let mut r: u64 = 7;
        let mut u = move || {
            r = r
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (r >> 11) as f64 / (1u64 << 53) as f64
        };
        let sites: Vec<Site> = (0..216)
            .map(|k| Site {
                x: DVec3::new((k % 6) as f64, ((k / 6) % 6) as f64, (k / 36) as f64)
                    + DVec3::splat(0.5)
                    + 0.2 * DVec3::new(u() - 0.5, u() - 0.5, u() - 0.5),
                r: 0.3 + 0.15 * u(),
            })
            .collect();
        for i in [0, 43, 100, 215] {
            let full = radical_cell_volume(i, &sites, &b);
            let near = radical_cell_volume_near(i, &sites, &b, 3.0);
            let tiny = radical_cell_volume_near(i, &sites, &b, 0.5);
            assert!((near - full).abs() < 1e-12 * full, "{i}: {near} {full}");
            assert!((tiny - full).abs() < 1e-12 * full);
        }
    }
}
