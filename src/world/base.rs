//! The rough base: glued spheres resting on the plate at random, non-overlapping positions.
//!
//! Random sequential addition of discs of radius r_w in the periodic l_x × l_z plane, with the
//! scene's random stream: candidate centres are drawn uniformly and kept if they are at least
//! 2 r_w from every kept centre (periodic images included), until N = round(c l_x l_z/(π r_w²)).

use rand::Rng;

/// Place `n` discs of radius `r` in the periodic box; `None` if the attempts run out.
pub fn random_discs<R: Rng>(
    rng: &mut R,
    n: usize,
    r: f64,
    lx: f64,
    lz: f64,
) -> Option<Vec<(f64, f64)>> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(n);
    let min2 = (2.0 * r) * (2.0 * r);
    let max_attempts = 2_000_000usize.max(2000 * n);
    let mut attempts = 0;
    while out.len() < n {
        attempts += 1;
        if attempts > max_attempts {
            return None;
        }
        let x = rng.random::<f64>() * lx;
        let z = rng.random::<f64>() * lz;
        let ok = out.iter().all(|&(px, pz)| {
            let mut dx = x - px;
            let mut dz = z - pz;
            dx -= lx * (dx / lx).round();
            dz -= lz * (dz / lz).round();
            dx * dx + dz * dz >= min2
        });
        if ok {
            out.push((x, z));
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn discs_do_not_overlap_across_periodic_images() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        let (lx, lz, r) = (0.1, 0.1, 0.005);
        let n = (0.5 * lx * lz / (std::f64::consts::PI * r * r)).round() as usize;
        let d = random_discs(&mut rng, n, r, lx, lz).unwrap();
        assert_eq!(d.len(), n);
        for i in 0..n {
            for j in 0..i {
                let mut dx = d[i].0 - d[j].0;
                let mut dz = d[i].1 - d[j].1;
                dx -= lx * (dx / lx).round();
                dz -= lz * (dz / lz).round();
                assert!(dx * dx + dz * dz >= 4.0 * r * r * (1.0 - 1e-12));
            }
        }
    }
}
