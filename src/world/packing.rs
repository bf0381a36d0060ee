//! The initial loose packing: a jittered lattice in a tall box, filled layer by layer from the
//! bottom. Sites whose sphere would come within 0.1 d of an obstacle (the intruder, periodic
//! images included) are skipped, and layers are added until the bed has its count.

use glam::DVec3;
use rand::Rng;

/// A sphere the lattice must avoid.
#[derive(Debug, Clone, Copy)]
pub struct Obstacle {
    pub centre: DVec3,
    pub radius: f64,
}

/// Lattice parameters, all in metres except the counts.
#[derive(Debug, Clone, Copy)]
pub struct Lattice {
    pub count: usize,
    pub diameter: f64,
    pub spacing_d: f64,
    pub jitter_d: f64,
    /// Centre height of the first layer [m].
    pub y_first: f64,
    pub lx: f64,
    pub lz: f64,
}

/// Lattice sites (jittered), bottom layer first.
pub fn jittered_lattice<R: Rng>(rng: &mut R, l: &Lattice, obstacles: &[Obstacle]) -> Vec<DVec3> {
    let a = l.spacing_d * l.diameter;
    let nx = ((l.lx / a).floor() as usize).max(1);
    let nz = ((l.lz / a).floor() as usize).max(1);
    let (ax, az) = (l.lx / nx as f64, l.lz / nz as f64);
    let jit = l.jitter_d * l.diameter;
    let r = 0.5 * l.diameter;
    let mut out = Vec::with_capacity(l.count);
    let mut layer = 0usize;
    while out.len() < l.count {
        let y = l.y_first + layer as f64 * a;
        'site: for iz in 0..nz {
            for ix in 0..nx {
                if out.len() == l.count {
                    break 'site;
                }
                let mut p = DVec3::new((ix as f64 + 0.5) * ax, y, (iz as f64 + 0.5) * az);
                p += DVec3::new(
                    rng.random_range(-jit..=jit),
                    rng.random_range(-jit..=jit),
                    rng.random_range(-jit..=jit),
                );
                let clear = obstacles.iter().all(|o| {
                    let mut d = p - o.centre;
                    d.x -= l.lx * (d.x / l.lx).round();
                    d.z -= l.lz * (d.z / l.lz).round();
                    d.length() >= o.radius + r + 0.1 * l.diameter
                });
                if clear {
                    out.push(p);
                }
            }
        }
        layer += 1;
        if layer > 1_000_000 {
            break;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn lattice_is_non_overlapping_and_avoids_obstacles() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
        let l = Lattice {
            count: 500,
            diameter: 0.005,
            spacing_d: 1.1,
            jitter_d: 0.04,
            y_first: 0.01,
            lx: 0.05,
            lz: 0.05,
        };
        let obs = [Obstacle {
            centre: DVec3::new(0.025, 0.03, 0.025),
            radius: 0.01,
        }];
        let p = jittered_lattice(&mut rng, &l, &obs);
        assert_eq!(p.len(), 500);
        for i in 0..p.len() {
            assert!((p[i] - obs[0].centre).length() >= 0.0125);
            for j in 0..i {
                let mut d = p[i] - p[j];
                d.x -= l.lx * (d.x / l.lx).round();
                d.z -= l.lz * (d.z / l.lz).round();
                assert!(d.length() >= 0.005, "{i} {j} overlap");
            }
        }
    }
}
