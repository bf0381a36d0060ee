//! Numerical hard cases (issue: performance, "numerical stability on hard cases").
//!
//! 1. The three-particle test of `tests/reference/three_particle_test.md`: a 0.5 mm grain
//!    between two frozen 10 mm spheres (size ratio 20), Hooke + linear history friction,
//!    dt = 1e-6 s. With the synchronized step all four acceptance checks pass; with the common
//!    velocity-Verlet step the grain sticks and checks (b)–(d) fail, as the reference
//!    documents (Vyas et al. 2025). Frame: the reference's z (walls, gravity) is our y, its y
//!    (periodic) our z; x is shifted by +0.03 m into [0, l_x).
//! 2. Heavy intruders (d_I/d_p = 8 and 10, mass ratios 512 and 1000) in a settling bed: no
//!    overlap inflation, finite energy, a bounded tether force.
//! 3. A particle far above the bed (the cell grid caps its layers) and a particle faster than
//!    the skin allows per step (the list is rebuilt before the forces, so no contact is
//!    missed).
//!
//! The 5 m/s impact on a glued base sphere is in `tests/collisions.rs`; dt beyond the
//! stability limit in `tests/reliability.rs`.

mod common;
use common::*;

fn three_particle_scene(integrator: &str) -> String {
    format!(
        "Scene(name: \"three\", domain: Domain(lx: 0.06, lz: 0.04), gravity: Gravity(g: 9.81, theta_deg: 0.0),
         species: [Species(name: \"grain\", diameter: 0.0005, density: 2500.0), Species(name: \"big\", diameter: 0.01, density: 2500.0)],
         contact: Contact(normal: Hooke(k_n: 1e4), damping: Restitution(e: 0.5), tangential: LinearHistory(k_t: 8235.0, eta_t: 0.0, mu: 0.5)),
         particles: [Particle(species: \"grain\", position: (0.035, 0.021600537, 0.020027937))],
         glued: [Glued(species: \"big\", position: (0.03, 0.02, 0.02)), Glued(species: \"big\", position: (0.04, 0.02, 0.02))],
         walls: [Wall(y: 0.0, facing: Up), Wall(y: 0.04, facing: Down)],
         time: Time(dt: 1e-6, duration: 0.3, integrator: {integrator}))"
    )
}

struct ThreeParticle {
    ke_30k: f64,
    ke_60k: f64,
    /// (time, angle from the top in degrees) when both contacts were lost.
    release: Option<(f64, f64)>,
    max_kd_over_mg: f64,
    y_at_02: f64,
}

fn run_three_particle(integrator: &str) -> ThreeParticle {
    let mut s = sim(&three_particle_scene(integrator));
    let m = 2500.0 * std::f64::consts::PI * 0.0005f64.powi(3) / 6.0;
    let mg = m * 9.81;
    let (mut ke_30k, mut ke_60k, mut release, mut max_kd, mut y02) = (0.0, 0.0, None, 0.0f64, 0.0);
    let mut touching_before = true;
    for n in 1..=200_000u64 {
        s.step(true);
        let (x, v, _) = body(&s, 0);
        if n == 30_000 {
            ke_30k = 0.5 * m * v.length_squared();
        }
        if n == 60_000 {
            ke_60k = 0.5 * m * v.length_squared();
        }
        // overlaps with the two frozen spheres
        let mut touching = 0;
        for g in 0..2 {
            let d = 0.00525 - (x - s.state.glued.x[g]).length();
            if d > 0.0 {
                touching += 1;
                max_kd = max_kd.max(1e4 * d / mg);
            }
        }
        if release.is_none() && touching_before && touching == 0 && n > 1000 {
            let (dy, dz) = (x.y - 0.02, x.z - 0.02);
            release = Some((n as f64 * 1e-6, dz.abs().atan2(dy).to_degrees()));
        }
        touching_before = touching > 0 || touching_before && release.is_none() && n < 1000;
        if n == 200_000 {
            y02 = x.y;
        }
    }
    ThreeParticle {
        ke_30k,
        ke_60k,
        release,
        max_kd_over_mg: max_kd,
        y_at_02: y02,
    }
}

#[test]
fn three_particle_test_synchronized_passes_and_common_verlet_fails() {
    // (a) KE at 0.03 s and 0.06 s within 1 % of the closed-form table (both integrators)
    let table = [(30_000, 1.0732e-13), (60_000, 1.0536e-12)];
    let sync = run_three_particle("Synchronized");
    assert!(
        (sync.ke_30k / table[0].1 - 1.0).abs() < 0.01,
        "synchronized: KE(0.03 s) = {}",
        sync.ke_30k
    );
    assert!(
        (sync.ke_60k / table[1].1 - 1.0).abs() < 0.01,
        "synchronized: KE(0.06 s) = {}",
        sync.ke_60k
    );
    // (b) release before 0.16 s at 65°–78°; (c) k_n δ/(m g) < 2; (d) below y = 0.01 m at 0.2 s
    let (t, angle) = sync.release.expect("the grain leaves the spheres");
    assert!(
        t < 0.16 && (65.0..=78.0).contains(&angle),
        "release at t = {t} s, {angle}°"
    );
    assert!(
        sync.max_kd_over_mg < 2.0,
        "k_n δ/(m g) = {}",
        sync.max_kd_over_mg
    );
    assert!(
        sync.y_at_02 < 0.01,
        "grain at y = {} at 0.2 s",
        sync.y_at_02
    );
    // the common step: (a) holds, (b)-(d) fail — the grain sticks, the overlap inflates
    let common = run_three_particle("VelocityVerlet");
    assert!(
        (common.ke_30k / table[0].1 - 1.0).abs() < 0.01,
        "common: KE(0.03 s) = {}",
        common.ke_30k
    );
    assert!(
        common
            .release
            .is_none_or(|(t, a)| t >= 0.16 || !(65.0..=78.0).contains(&a)),
        "common step releases correctly?"
    );
    assert!(
        common.max_kd_over_mg > 2.0,
        "common step: overlap inflation expected, k_n δ/(m g) = {}",
        common.max_kd_over_mg
    );
    assert!(
        common.y_at_02 > 0.01,
        "common step: the grain stays up (y = {})",
        common.y_at_02
    );
}

fn intruder_bed(d_over_dp: f64, integrator: &str) -> (f64, f64, f64, f64) {
    let d = 0.005 * d_over_dp;
    let text = format!(
        "Scene(name: \"heavy\", seed: 2, domain: Domain(lx: 0.07, lz: 0.07), gravity: Gravity(g: 9.81, theta_deg: 0.0),
         species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0), Species(name: \"base\", diameter: 0.01, density: 2500.0)],
         contact: {TABLE1}, bed: Bed(species: \"bed\", count: 4000, packing: Packing(speed: 0.0)),
         base: RoughBase(species: \"base\", coverage: 0.45),
         intruder: Intruder(diameter: {d:e}, density: 2500.0, y0: 0.06, k_s: 80.0),
         time: Time(dt: 1e-5, duration: 1.0, integrator: {integrator}))"
    );
    let mut s = sim(&text);
    let weight = 2500.0 * std::f64::consts::PI * d * d * d / 6.0 * 9.81;
    let (mut max_ov, mut max_fs, mut max_ke) = (0.0f64, 0.0f64, 0.0f64);
    for n in 1..=25_000u64 {
        let diag = n % 50 == 0;
        s.step(diag);
        max_fs = max_fs.max(s.spring_force.abs());
        if diag {
            let ke = s.state.kinetic_energy(&s.model);
            assert!(ke.is_finite());
            max_ke = max_ke.max(ke);
            max_ov = max_ov.max(s.forces.max_overlap().0);
        }
    }
    (
        max_ov,
        max_fs / weight,
        max_ke,
        s.state.kinetic_energy(&s.model),
    )
}

/// The intruder (y0 = 0.06 m, its bottom at least 4 d_p above the base) is buried by a pour of
/// 4,000 particles in a 14 d_p box. Bounds: the bed falls onto it from up to ~0.1 m (impacts
/// below 1.5 m/s, whose Hertz overlap against an intruder is < 0.04 d_p by the Table 1
/// reference); pile-ups of several particles raise that, so no overlap may exceed 0.1 of the
/// smaller diameter (measured: 0.02–0.06; the integrator artifact of the three-particle test
/// inflates overlaps a hundredfold); the spring holds the
/// intruder within a few weights (the bed load on it is of the order of its weight); the
/// energy decays after the pour. Both integrators are checked.
#[test]
fn heavy_intruders_stay_well_behaved() {
    for d in [8.0, 10.0] {
        for integ in ["VelocityVerlet", "Synchronized"] {
            let (ov, fs, ke_max, ke_end) = intruder_bed(d, integ);
            assert!(ov < 0.1, "d_I/d_p = {d} {integ}: max overlap {ov} d");
            assert!(fs < 10.0, "d_I/d_p = {d} {integ}: |F_s| up to {fs} weights");
            assert!(
                ke_end < ke_max,
                "d_I/d_p = {d} {integ}: energy decays ({ke_end} < {ke_max})"
            );
        }
    }
}

#[test]
fn far_ejected_and_too_fast_particles_are_handled() {
    // a particle 50 m above a small bed falls freely; the cell grid stays small
    let text = format!(
        "Scene(name: \"eject\", domain: Domain(lx: 0.03, lz: 0.03), gravity: Gravity(g: 9.81, theta_deg: 0.0),
         species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0)], contact: {TABLE1},
         bed: Bed(species: \"bed\", count: 100, packing: Packing(speed: 0.0)),
         particles: [Particle(species: \"bed\", position: (0.015, 50.0, 0.015))],
         walls: [Wall(y: 0.0, facing: Up)], time: Time(dt: 1e-5, duration: 1.0))"
    );
    let mut s = sim(&text);
    let id = 100;
    for _ in 0..2000 {
        s.step(false);
    }
    let (x, v, _) = body(&s, id);
    let t = s.time();
    assert!(
        (x.y - (50.0 - 0.5 * 9.81 * t * t)).abs() < 1e-9,
        "free fall: y = {}",
        x.y
    );
    assert!((v.y + 9.81 * t).abs() < 1e-9);
    assert!(
        s.lists.grid.ncells() < 10_000,
        "the grid is capped: {} cells",
        s.lists.grid.ncells()
    );
    // a particle at 20 m/s (0.2 mm per step, twice the 0.2 mm skin) hits a resting one
    let text = format!(
        "Scene(name: \"fast\", domain: Domain(lx: 0.1, lz: 0.1), gravity: Gravity(g: 0.0, theta_deg: 0.0),
         species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0)], contact: {TABLE1},
         particles: [Particle(species: \"bed\", position: (0.01, 0.05, 0.05), velocity: (20.0, 0.0, 0.0)),
                     Particle(species: \"bed\", position: (0.05, 0.05, 0.05))],
         time: Time(dt: 1e-5, duration: 1.0, unsafe_dt: true), neighbour: Neighbour(skin: 0.0002))"
    );
    let mut s = sim(&text);
    for _ in 0..400 {
        s.step(false);
    }
    let (_, v0, _) = body(&s, 0);
    let (_, v1, _) = body(&s, 1);
    // equal masses, restitution ≈ 0.88 (the phase-scan spread is a few per cent at 20 m/s)
    let e = (v1.x - v0.x) / 20.0;
    assert!(
        (e - 0.88).abs() < 0.05,
        "the collision happened with its restitution: e = {e}, v0 = {v0:?}, v1 = {v1:?}"
    );
    assert!((v0.x + v1.x - 20.0).abs() < 1e-9, "momentum conserved");
}
