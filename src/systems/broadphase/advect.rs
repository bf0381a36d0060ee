//! The mean-flow profile of the Advected rebuild test: the mean u_x of the mobile particles
//! in bins of y measured at a list build, U(y) linear between bin centres and constant
//! beyond. A particle's displacement is tested relative to U(y_ref) t, so the shear of a
//! chute flow does not trigger rebuilds by itself; `g`, the profile's largest slope, bounds
//! what the relative motion of two particles can add.

use crate::state::{Centre, State};
use crate::team;

/// Smallest and largest y of `x` (∞, −∞ when empty), on the team for many points.
pub fn y_range<P: Centre + Sync>(x: &[P]) -> (f64, f64) {
    let range = |r: std::ops::Range<usize>| {
        x[r].iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                let y = p.centre().y;
                (lo.min(y), hi.max(y))
            })
    };
    team::reduce(
        team::worth(x.len()),
        x.len(),
        (f64::INFINITY, f64::NEG_INFINITY),
        range,
        |a, b| (a.0.min(b.0), a.1.max(b.1)),
    )
}

/// The mean u_x profile measured at a list build: values at bin centres y0 + (k + ½) dy,
/// linear in between, constant beyond; `g` its largest slope [1/s].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AdvectProfile {
    pub y0: f64,
    pub dy: f64,
    pub u: Vec<f64>,
    pub g: f64,
}

impl AdvectProfile {
    /// Measure the profile of the mobile particles in bins of `dy`.
    pub fn measure(st: &State, dy: f64) -> AdvectProfile {
        let (lo, hi) = y_range(&st.kin);
        if !lo.is_finite() {
            return AdvectProfile {
                y0: 0.0,
                dy,
                u: vec![0.0],
                g: 0.0,
            };
        }
        let nb = ((((hi - lo) / dy).floor() as usize) + 1).min(100_000);
        let (mut sum, mut cnt) = (vec![0.0; nb], vec![0u32; nb]);
        for k in &st.kin {
            let (p, v) = (k.x, k.v);
            let k = (((p.y - lo) / dy) as usize).min(nb - 1);
            sum[k] += v.x;
            cnt[k] += 1;
        }
        let mut u = vec![0.0; nb];
        let mut last = None;
        for k in 0..nb {
            if cnt[k] > 0 {
                u[k] = sum[k] / cnt[k] as f64;
                last = Some(u[k]);
            } else {
                u[k] = last.unwrap_or(0.0);
            }
        }
        let g = u
            .windows(2)
            .map(|w| (w[1] - w[0]).abs() / dy)
            .fold(0.0, f64::max);
        AdvectProfile { y0: lo, dy, u, g }
    }

    /// U(y) [m/s].
    #[inline]
    pub fn at(&self, y: f64) -> f64 {
        let s = (y - self.y0) / self.dy - 0.5;
        if s <= 0.0 {
            return self.u[0];
        }
        let k = s.floor() as usize;
        if k + 1 >= self.u.len() {
            return *self.u.last().unwrap_or(&0.0);
        }
        let f = s - k as f64;
        self.u[k] + f * (self.u[k + 1] - self.u[k])
    }
}
