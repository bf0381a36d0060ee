//! The watchdog: non-finite values, overlaps beyond the scene's bound, or particles that
//! left the domain through a wall stop the run with a diagnosis instead of garbage.

use crate::scene::derived::shortest_contact;
use crate::scene::resolve::Model;
use crate::scene::schema::Scene;
use crate::state::State;
use crate::systems::contact_pass::forces::{ForceWork, PartnerKind};

/// Why a run was stopped.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{message}")]
pub struct Diagnosis {
    pub step: u64,
    pub message: String,
}

/// A dt that would have been safe: half the current one, and at most t_c/20 of the
/// shortest contact at the reference impact speed.
pub fn suggested_dt(scene: &Scene, model: &Model) -> f64 {
    let half = 0.5 * model.dt;
    match shortest_contact(scene, model) {
        Some((_, tc)) => half.min(tc / 20.0),
        None => half,
    }
}

fn describe(st: &State, slot: usize) -> String {
    let (x, v) = (st.kin[slot].x, st.kin[slot].v);
    format!(
        "particle id {} at ({:.5}, {:.5}, {:.5}) m, v = ({:.3}, {:.3}, {:.3}) m/s",
        st.id[slot], x.x, x.y, x.z, v.x, v.y, v.z
    )
}

/// Check the state after a diagnostic force evaluation.
pub fn check(
    scene: &Scene,
    model: &Model,
    st: &State,
    forces: &ForceWork,
) -> Result<(), Diagnosis> {
    let dt_hint = || {
        format!(
            "suggested dt: {:.2e} s (current {:.2e} s)",
            suggested_dt(scene, model),
            model.dt
        )
    };
    for a in 0..st.n() {
        let k = &st.kin[a];
        if !(k.x.is_finite() && k.v.is_finite() && k.w.is_finite() && st.f[a].is_finite()) {
            return Err(Diagnosis {
                step: st.step,
                message: format!(
                    "non-finite state at step {} (t = {:.6} s): {}; the integration is unstable. {}",
                    st.step,
                    st.step as f64 * model.dt,
                    describe(st, a),
                    dt_hint()
                ),
            });
        }
    }
    for w in &model.walls {
        for a in 0..st.n() {
            let h = if w.up {
                st.kin[a].x.y - w.y
            } else {
                w.y - st.kin[a].x.y
            };
            if h < 0.0 {
                return Err(Diagnosis {
                    step: st.step,
                    message: format!(
                        "{} has passed through the wall y = {} m at step {}: it moved more than its radius in one step or was pushed through. {}",
                        describe(st, a),
                        w.y,
                        st.step,
                        dt_hint()
                    ),
                });
            }
        }
    }
    if forces.diag_valid {
        let (ov, worst) = forces.max_overlap();
        if ov > scene.watchdog.max_overlap_d {
            let what = match worst {
                Some((a, b, kind)) => {
                    let partner = match kind {
                        PartnerKind::Mobile => describe(st, b as usize),
                        PartnerKind::Glued => {
                            format!("glued sphere id {}", st.glued.id[b as usize])
                        }
                        PartnerKind::Wall => format!("wall y = {} m", model.walls[b as usize].y),
                    };
                    format!("between {} and {}", describe(st, a as usize), partner)
                }
                None => String::new(),
            };
            return Err(Diagnosis {
                step: st.step,
                message: format!(
                    "overlap of {:.3} diameters {what} at step {} exceeds the bound watchdog.max_overlap_d = {}. {}",
                    ov,
                    st.step,
                    scene.watchdog.max_overlap_d,
                    dt_hint()
                ),
            });
        }
    }
    Ok(())
}
