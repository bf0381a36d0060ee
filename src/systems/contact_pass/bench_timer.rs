//! A timer of the batched kernel alone on synthetic contacts, for `benches/contact_kernel.rs`
//! (not used by the simulation).

use super::batch::{Batch, LANES, kernel_lanes};
#[cfg(target_arch = "x86_64")]
use super::scan::simd_level;
use crate::contact::params::PairParams;
use crate::contact::traits::Law;

/// Time the batched kernel alone on `n` synthetic Table 1 contacts (for benches): returns
/// seconds per contact.
pub fn time_kernel_batched(n: usize, reps: usize) -> f64 {
    use crate::contact::damping_eq8::Eq8Damping;
    use crate::contact::normal_hertz::Hertz;
    use crate::contact::tangential_eq9_history::Eq9History;
    use crate::contact::traits::LawOf;
    type Eq89 = LawOf<Hertz, Eq8Damping, Eq9History, false>;
    let pp = [PairParams {
        inv_4rstar: 200.0,
        kn: 6.41e4,
        cn: 0.2,
        kt: 18314.0,
        ct: 0.1,
        mu: 0.5,
        fn_min: f64::NEG_INFINITY,
        roll: Default::default(),
    }];
    let mut b = Batch::new();
    for l in 0..LANES {
        let a = l as f64 * 0.1;
        b.rx[l] = 0.00499 - 1e-6 * a;
        b.ry[l] = 1e-5 * a;
        b.rz[l] = 2e-5;
        b.r2[l] = b.rx[l] * b.rx[l] + b.ry[l] * b.ry[l] + b.rz[l] * b.rz[l];
        b.rs[l] = 0.005;
        b.dvx[l] = -0.1;
        b.dvy[l] = 0.05 * a;
        b.hx[l] = 1e-7;
        b.hy[l] = 2e-7 * a;
    }
    b.n = LANES;
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        for _ in 0..n / LANES {
            #[cfg(target_arch = "x86_64")]
            {
                if simd_level() == 2 {
                    unsafe { kern512::<Eq89>(&mut b, &pp) };
                } else {
                    kernel_lanes::<Eq89, true>(&mut b, &pp, 1e-5);
                }
            }
            acc += b.fx[3];
            b.hx[0] = 1e-7;
        }
    }
    std::hint::black_box(acc);
    t0.elapsed().as_secs_f64() / (reps * (n / LANES) * LANES) as f64
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn kern512<L: Law>(b: &mut Batch, pp: &[PairParams]) {
    kernel_lanes::<L, true>(b, pp, 1e-5)
}
