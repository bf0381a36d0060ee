//! Spring-dashpot rolling resistance (`rolling: Sds(k_r, gamma_r, mu_r)`, LAMMPS `rolling
//! sds`), closed form, and its rolling displacement ξ_r kept as a contact history.
//!
//! A sphere (m, R) on a plane inclined at θ (gravity tilted, a flat wall), friction holding
//! the contact point. Torque balance about the centre with the tangential force F_t and the
//! rolling torque τ_r = R F_r (R* = R against a wall): (2/5) m R² α = F_t R − τ_r,
//! m a = m g sin θ − F_t, a = R α. The sds torque is capped at μ_r R |F_n| = μ_r R m g cos θ:
//! - tan θ < μ_r: the spring holds the sphere at rest (F_r = F_t = m g sin θ under the cap;
//!   ξ_r = m g sin θ / k_r). This needs ξ_r to persist from step to step: a spring that forgot
//!   it would give F_r = −k_r v_r dt − γ_r v_r, a dashpot, and the sphere would roll down at
//!   (5/7) g sin θ, 1.6 cm in 0.3 s at 3°.
//! - tan θ > μ_r: the torque stays at the cap and the sphere rolls down at
//!   a = (5/7) g (sin θ − μ_r cos θ).
//!
//! Tolerances: velocity Verlet integrates a constant acceleration exactly; F_n = m g cos θ
//! (the sphere starts at its static overlap); the capped F_r points along −v_r exactly. What
//! the start excites is the contact's tangential mode (k_t s ≈ 250 N/m, damping ratio ≈ 0.08,
//! ω ≈ 2300 rad/s), which rings down as e^(−180 t/s): the acceleration is taken from v
//! between 0.1 s and 0.2 s, where that ring is below 1e-10 m/s, so it agrees to round-off;
//! 1e-6 relative leaves a wide margin (between 0.05 s and 0.1 s the ring still gives 1.2e-6). At rest the springs' give is ξ_t + ξ_r ≈ 3e-7 + 8e-8 m: the sphere
//! stays within 2e-6 m of where it was put, and moves less than 1e-9 m in the last 0.1 s.

mod common;
use common::*;

const D: f64 = 0.005;
const RHO: f64 = 2500.0;
const G: f64 = 9.81;
const MU_R: f64 = 0.1;

/// One sphere at rest on a flat wall at its static overlap, gravity tilted by `theta_deg`,
/// the Table 1 contact with `rolling`.
fn sphere_on_slope(theta_deg: f64, rolling: &str) -> granlift::sim::Sim {
    let r = D / 2.0;
    let m = RHO * std::f64::consts::PI * D.powi(3) / 6.0;
    let fn_ = m * G * theta_deg.to_radians().cos();
    // static overlap on a flat wall: F_n = k_n sqrt(δ/(4R*)) δ with R* = r
    let delta = (fn_ / 6.41e4 * (4.0 * r).sqrt()).powf(2.0 / 3.0);
    let contact = TABLE1.replace("mu: 0.5)", &format!("mu: 0.5){rolling}"));
    let text = format!(
        "Scene(name: \"sds\", domain: Domain(lx: 0.1, lz: 0.1), gravity: Gravity(g: {G}, theta_deg: {theta_deg}),
         species: [Species(name: \"s\", diameter: {D:e}, density: {RHO:e})], contact: {contact},
         particles: [Particle(species: \"s\", position: (0.05, {:e}, 0.05))],
         walls: [Wall(y: 0.0, facing: Up)], time: Time(dt: 1e-5, duration: 1.0))",
        r - delta
    );
    sim(&text)
}

fn sds() -> String {
    format!(", rolling: Sds(k_r: 1000.0, gamma_r: 0.2, mu_r: {MU_R})")
}

#[test]
fn sds_holds_a_sphere_at_rest_on_a_slope_below_atan_mu_r() {
    // tan 3° = 0.052 < μ_r = 0.1
    let mut s = sphere_on_slope(3.0, &sds());
    let (x0, _, _) = body(&s, 0);
    for _ in 0..20_000 {
        s.step(false);
    }
    let (x1, _, _) = body(&s, 0);
    for _ in 0..10_000 {
        s.step(false);
    }
    let (x2, v2, w2) = body(&s, 0);
    assert!(
        (x2.x - x0.x).abs() < 2e-6,
        "moved {} m down the slope",
        x2.x - x0.x
    );
    assert!(
        (x2.x - x1.x).abs() < 1e-9,
        "still moving: {} m in 0.1 s",
        x2.x - x1.x
    );
    assert!(
        v2.length() < 1e-7 && w2.length() < 1e-4,
        "v = {v2}, ω = {w2}"
    );

    // the same sphere without rolling resistance rolls away: a = (5/7) g sin θ
    let mut free = sphere_on_slope(3.0, "");
    for _ in 0..30_000 {
        free.step(false);
    }
    let (xf, _, _) = body(&free, 0);
    let a = 5.0 / 7.0 * G * 3f64.to_radians().sin();
    let d = 0.5 * a * 0.3f64.powi(2);
    assert!(
        ((xf.x - x0.x) - d).abs() < 1e-3 * d,
        "free sphere moved {} m, closed form {d} m",
        xf.x - x0.x
    );
}

#[test]
fn sds_sphere_rolls_down_a_steeper_slope_at_five_sevenths_g_sin_minus_mu_r_cos() {
    // tan 8° = 0.141 > μ_r: the torque sits at the cap
    let theta = 8f64.to_radians();
    let mut s = sphere_on_slope(8.0, &sds());
    let mut v_at = |n: u64| {
        while s.state.step < n {
            s.step(false);
        }
        let (_, v, w) = body(&s, 0);
        // rolling, not sliding: the contact point is at rest to the spring's give
        assert!(
            (v.x + w.z * D / 2.0).abs() < 1e-4 * v.x,
            "slip {}",
            v.x + w.z * D / 2.0
        );
        v.x
    };
    let (v1, v2) = (v_at(10_000), v_at(20_000));
    let a = (v2 - v1) / 0.1;
    let exact = 5.0 / 7.0 * G * (theta.sin() - MU_R * theta.cos());
    assert!(
        (a - exact).abs() < 1e-6 * exact,
        "a = {a} m/s², closed form {exact}"
    );
}

/// A bed with sds rolling resistance stopped at a checkpoint and resumed gives the same
/// particles to the bit as the uninterrupted run: the rolling displacements are carried
/// across a list rebuild (by slot through the re-sort, by id for the base and wall pairs)
/// and through the checkpoint (dropping them there makes the runs differ at once).
#[test]
fn a_bed_with_sds_resumes_from_a_checkpoint_bit_for_bit() {
    use granlift::output::checkpoint::{CheckpointMeta, VERSION, decode, encode_all};
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/quick.ron"))
        .expect("scenes/quick.ron");
    let text = text.replace(
        "mu: 0.5),",
        &format!("mu: 0.5), rolling: Sds(k_r: 200.0, gamma_r: 0.05, mu_r: {MU_R}),"),
    );
    assert!(
        text.contains("Sds("),
        "the quick scene's contact block takes the model"
    );
    let mut a = sim(&text);
    // settle into contact (the packing falls onto the base for 0.3 s), then stop at a step
    // between two rebuilds
    for _ in 0..25_037 {
        a.step(false);
    }
    // a rebuild (re-sort, new rows, histories carried by slot, the wall and base pairs' by
    // id) keeps every rolling displacement of every pair, whichever way round it is stored
    let key = |v: &[(u32, u32, glam::DVec3)]| {
        let mut k: Vec<_> = v
            .iter()
            .map(|&(o, p, h)| (o.min(p), o.max(p), h.to_array().map(f64::to_bits)))
            .collect();
        k.sort();
        k
    };
    let before = key(&a.lists.export_roll_history(&a.state));
    a.lists.rebuild(&mut a.state, &a.model);
    assert_eq!(key(&a.lists.export_roll_history(&a.state)), before);
    // and so does a rebuild from exported histories, all by id (the path of an insertion)
    let (h, r) = (
        a.lists.export_history(&a.state),
        a.lists.export_roll_history(&a.state),
    );
    a.lists
        .rebuild_with_histories(&mut a.state, &a.model, &h, &r);
    assert_eq!(key(&a.lists.export_roll_history(&a.state)), before);
    let history = a.lists.export_history(&a.state);
    let roll = a.lists.export_roll_history(&a.state);
    assert!(
        roll.len() > 1000,
        "only {} rolling displacements",
        roll.len()
    );
    assert!(roll.iter().all(|e| e.2.is_finite()));
    let c = a.lists.criterion_state();
    let meta = CheckpointMeta {
        version: VERSION,
        scene_hash: String::new(),
        step: a.state.step,
        n: a.state.n(),
        n_small: a.state.n_small,
        n_glued: a.state.glued.len(),
        n_history: history.len(),
        n_roll_history: roll.len(),
        rebuilds: a.lists.rebuilds,
        last_build_step: a.lists.last_build_step,
        common: [c.x, c.y, c.z],
        advect: a.lists.advect.clone(),
        spring_force: a.spring_force,
        streams: Default::default(),
        observers: serde_json::Value::Null,
        wall_s: 0.0,
        image: Vec::new(),
    };
    let bytes = encode_all(&meta, &a.state, &history, &roll);
    let radii: Vec<f64> = a.model.species.iter().map(|s| s.radius).collect();
    let ck = decode(&bytes, "sds.bin", &|s| radii[s as usize]).expect("the checkpoint reads");
    assert_eq!(ck.roll_history, roll);
    let mut b = granlift::sim::Sim::from_checkpoint(scene(&text), &ck).expect("it resumes");
    let rebuilds = a.lists.rebuilds;
    for _ in 0..2_000 {
        a.step(false);
        b.step(false);
    }
    assert!(
        a.lists.rebuilds >= rebuilds + 2,
        "the lists were rebuilt {} times meanwhile",
        a.lists.rebuilds - rebuilds
    );
    assert_same_particles(&a, &b);
}
