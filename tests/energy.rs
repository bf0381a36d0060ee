//! Damping and friction off: the energy (kinetic + elastic) of a dense elastic gas between
//! two walls, over thousands of collisions, stays within a small bound and its error shrinks
//! like dt² (velocity Verlet is second order).
//!
//! Measure: rms over the run of (E(t) − E(0))/E(0), sampled every 1e-5 s. The trajectories
//! are chaotic, so single extremes are noisy; the rms over ~4·10⁴ contact samples is not.
//! Measured (this machine): Hertz 9.5e-6 at dt = 4e-6 s and 3.5e-7 at 1e-6 s (ratio 27);
//! Hooke 4.1e-5 and 1.1e-6 (ratio 38). Second order gives 16; first order 4. The test asks for
//! a ratio above 8 (an order above 1.5) and an rms below 5e-5 at dt = 4e-6 s.

mod common;
use common::*;

fn gas(dt: f64, normal: &str) -> String {
    // 125 particles on a jittered lattice in a 0.04 m periodic box between two walls
    let mut ps = String::new();
    let mut k = 0u64;
    for i in 0..5 {
        for j in 0..5 {
            for l in 0..5 {
                k = k
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let r = |s: u64| ((k >> s) & 0xffff) as f64 / 65535.0 - 0.5;
                ps += &format!(
                    "Particle(species: \"bed\", position: ({:e}, {:e}, {:e}), velocity: ({:e}, {:e}, {:e})),",
                    0.004 + 0.008 * i as f64,
                    0.004 + 0.006 * j as f64,
                    0.004 + 0.008 * l as f64,
                    2.0 * r(0),
                    2.0 * r(16),
                    2.0 * r(32)
                );
            }
        }
    }
    format!(
        "Scene(name: \"gas\", domain: Domain(lx: 0.04, lz: 0.04), gravity: Gravity(g: 0.0, theta_deg: 0.0),
         species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0)],
         contact: Contact(normal: {normal}, damping: Undamped, tangential: Frictionless),
         particles: [{ps}], walls: [Wall(y: 0.0, facing: Up), Wall(y: 0.032, facing: Down)],
         time: Time(dt: {dt:e}, duration: 1.0, unsafe_dt: true), neighbour: Neighbour(skin: 0.001))"
    )
}

/// Kinetic + elastic energy: U = (2/5) F δ for Hertz (F ∝ δ^(3/2)), ½ F δ for Hooke.
fn energy(s: &granlift::sim::Sim, hertz: bool) -> f64 {
    use granlift::systems::contact_pass::forces::PartnerKind;
    let mut u = 0.0;
    for c in s.forces.records() {
        let ra = s.state.radius[c.a as usize];
        let rb = match c.kind {
            PartnerKind::Mobile => s.state.radius[c.b as usize],
            PartnerKind::Glued => s.state.glued.radius[c.b as usize],
            PartnerKind::Wall => 0.0,
        };
        let delta = ra + rb - c.r.length();
        u += if hertz { 0.4 } else { 0.5 } * c.f.length() * delta;
    }
    s.state.kinetic_energy(&s.model) + u
}

fn drift(dt: f64, normal: &str, t_end: f64) -> (f64, u64) {
    let hertz = normal.starts_with("Hertz");
    let mut s = sim(&gas(dt, normal));
    let e0 = energy(&s, hertz);
    let n = (t_end / dt).round() as u64;
    let every = (1e-5 / dt).round() as u64;
    let mut sq = 0.0;
    let mut m = 0u64;
    let mut contacts = 0;
    for k in 1..=n {
        let diag = k % every == 0;
        s.step(diag);
        if diag {
            contacts += s.forces.contacts();
            sq += ((energy(&s, hertz) - e0) / e0).powi(2);
            m += 1;
        }
    }
    ((sq / m as f64).sqrt(), contacts)
}

#[test]
fn elastic_energy_drift_is_bounded_and_second_order() {
    for normal in ["Hertz(k_n: 6.41e4)", "Hooke(k_n: 1e4)"] {
        let (coarse, n1) = drift(4e-6, normal, 0.05);
        let (fine, n2) = drift(1e-6, normal, 0.05);
        assert!(n1 > 10_000 && n2 > 10_000, "enough collisions: {n1}, {n2}");
        assert!(
            coarse < 5e-5,
            "{normal}: rms energy error {coarse} at dt = 4e-6"
        );
        assert!(
            coarse / fine > 8.0,
            "{normal}: error ratio {} for dt ratio 4",
            coarse / fine
        );
    }
}
