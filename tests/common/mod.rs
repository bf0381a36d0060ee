//! Helpers shared by the physics tests.
#![allow(dead_code)]

use glam::DVec3;
use granlift::scene::{self, Scene};
use granlift::sim::Sim;
use std::path::Path;

/// Table 1 of the paper as a RON contact block.
pub const TABLE1: &str = "Contact(normal: Hertz(k_n: 6.41e4), damping: Eq8(gamma_n: 23.01), \
    tangential: Eq9History(k_t: 18314.285714285714, gamma_t: 11.505, mu: 0.5))";

/// Parse and validate a scene given as RON text; panics with the rendered error.
pub fn scene(text: &str) -> Scene {
    match scene::load_text(Path::new("<test>"), text.to_string()) {
        Ok((s, _, _)) => s,
        Err(e) => panic!("{:?}", miette::Report::new(e)),
    }
}

/// Build a simulation (initial forces computed).
pub fn sim(text: &str) -> Sim {
    Sim::new(scene(text)).expect("scene builds")
}

/// Slot of a mobile particle id.
pub fn slot(sim: &Sim, id: u32) -> usize {
    sim.state.slot_of_id[id as usize] as usize
}

/// Position, velocity, angular velocity of a mobile particle id.
pub fn body(sim: &Sim, id: u32) -> (DVec3, DVec3, DVec3) {
    let s = slot(sim, id);
    (sim.state.kin[s].x, sim.state.kin[s].v, sim.state.kin[s].w)
}

/// The reference numbers computed independently of granlift (copied from
/// `../shared/reference/` into `tests/reference/` so a clean checkout has them).
pub fn reference(name: &str) -> serde_json::Value {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("reference")
        .join(name);
    let text =
        std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()));
    serde_json::from_str(&text).expect("reference JSON")
}

/// A bed with contacts (more than 1000 particles feel a torque, so the comparison covers the
/// contact forces), and every particle's id, x, v, ω, F and τ agree to the bit.
pub fn assert_same_particles(a: &Sim, b: &Sim) {
    let touching = a
        .state
        .t
        .iter()
        .filter(|t| t.length_squared() > 0.0)
        .count();
    assert!(touching > 1000, "only {touching} particles in contact");
    assert_eq!(a.state.n(), b.state.n());
    for k in 0..a.state.n() {
        assert_eq!(a.state.id[k], b.state.id[k]);
        for (p, q) in [
            (a.state.kin[k].x, b.state.kin[k].x),
            (a.state.kin[k].v, b.state.kin[k].v),
            (a.state.kin[k].w, b.state.kin[k].w),
            (a.state.f[k], b.state.f[k]),
            (a.state.t[k], b.state.t[k]),
        ] {
            assert_eq!(
                p.to_array().map(f64::to_bits),
                q.to_array().map(f64::to_bits),
                "slot {k}"
            );
        }
    }
}
