//! The stability of the time step: dt against the contact time t_c of the stiffest pair
//! type (from the RK4 binary collision at the reference impact speed): an error above
//! t_c/10 (unless `time.unsafe_dt`), a warning above t_c/20.

use super::checker::Checker;
use crate::scene::derived::{V_REF, pair_types};
use crate::scene::resolve::resolve;
use crate::scene::schema::*;

pub(super) fn check_time(scene: &Scene, c: &mut Checker) {
    let model = resolve(scene);
    let pairs = pair_types(scene, &model);
    let Some(worst) = pairs
        .iter()
        .min_by(|a, b| a.collision.t_c.total_cmp(&b.collision.t_c))
    else {
        return;
    };
    let tc = worst.collision.t_c;
    let dt = scene.time.dt;
    if dt > tc / 10.0 && !scene.time.unsafe_dt {
        c.err(&["time", "dt"],
            format!("dt = {dt:e} s is larger than t_c/10 for the {} contact (t_c = {tc:.4e} s at {V_REF} m/s impact, t_c/dt = {:.1})", worst.label, tc / dt),
            Some(format!("suggested dt: {:.2e} s (t_c/20); or set `unsafe_dt: true` for a deliberate stability study", tc / 20.0)));
    } else if dt > tc / 20.0 {
        c.warn(
            &["time", "dt"],
            format!(
                "t_c/dt = {:.1} for the {} contact: restitution errors of a few per cent",
                tc / dt,
                worst.label
            ),
            Some(format!("dt ≤ {:.2e} s gives t_c/dt ≥ 30", tc / 30.0)),
        );
    }
}
