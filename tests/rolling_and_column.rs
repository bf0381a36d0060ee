//! Two closed-form checks of the contact law against walls and glued spheres:
//! - a sphere sliding without spin on the plate starts rolling at v = 5/7 v0 after
//!   t = 2 v0 / (7 μ g) (Coulomb friction μ m g during sliding; I = 2/5 m r²);
//! - a settled column at θ = 0 presses on the base (glued spheres and plate) with exactly its
//!   weight.
//!
//! Tolerances: the rolling point is found to one step (1e-5 s of 0.058 s, 0.02 %) and the
//! sliding friction is exactly μ F_n with F_n = m g ± the damped normal oscillation, so 1 %
//! (the bound) has a wide margin. The column's base force equals the weight minus
//! Σ m a; averaged over 0.05 s of a column whose kinetic energy has decayed below 1e-7 J (rms speed 2 mm/s) the
//! remainder is far below 0.1 %.

mod common;
use common::*;

#[test]
fn sliding_sphere_reaches_rolling_at_five_sevenths() {
    let (d, rho, g, mu, v0) = (0.005f64, 2500.0f64, 9.81f64, 0.5f64, 1.0f64);
    let r = d / 2.0;
    let m = rho * std::f64::consts::PI * d.powi(3) / 6.0;
    // static overlap on a flat wall: m g = k_n sqrt(δ/(4R*)) δ with R* = r
    let delta = (m * g / 6.41e4 * (4.0 * r).sqrt()).powf(2.0 / 3.0);
    let text = format!(
        "Scene(name: \"roll\", domain: Domain(lx: 0.1, lz: 0.1), gravity: Gravity(g: {g}, theta_deg: 0.0),
         species: [Species(name: \"s\", diameter: {d:e}, density: {rho:e})], contact: {TABLE1},
         particles: [Particle(species: \"s\", position: (0.01, {:e}, 0.05), velocity: ({v0:e}, 0.0, 0.0))],
         walls: [Wall(y: 0.0, facing: Up)], time: Time(dt: 1e-5, duration: 1.0))",
        r - delta
    );
    let mut s = sim(&text);
    let slip = |s: &granlift::sim::Sim| {
        let (_, v, w) = body(s, 0);
        (v.x + w.z * r, v.x)
    };
    let (mut prev, mut vprev) = slip(&s);
    let mut t_roll = None;
    for n in 1..20_000u64 {
        s.step(false);
        let (sl, vx) = slip(&s);
        if sl <= 0.0 && prev > 0.0 {
            let f = prev / (prev - sl);
            t_roll = Some(((n - 1) as f64 + f) * 1e-5);
            vprev += f * (vx - vprev);
            break;
        }
        prev = sl;
        vprev = vx;
    }
    let t = t_roll.expect("the sphere starts rolling");
    let t_exact = 2.0 * v0 / (7.0 * mu * g);
    assert!(
        (t - t_exact).abs() < 0.01 * t_exact,
        "t_roll = {t}, exact {t_exact}"
    );
    assert!(
        (vprev - 5.0 / 7.0 * v0).abs() < 0.01 * 5.0 / 7.0 * v0,
        "v_roll = {vprev}"
    );
}

#[test]
fn settled_column_presses_on_the_base_with_its_weight() {
    let text = format!(
        "Scene(name: \"column\", seed: 3, domain: Domain(lx: 0.03, lz: 0.03), gravity: Gravity(g: 9.81, theta_deg: 0.0),
         species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0), Species(name: \"base\", diameter: 0.01, density: 2500.0)],
         contact: {TABLE1}, bed: Bed(species: \"bed\", count: 400, packing: Packing(speed: 0.0)),
         base: RoughBase(species: \"base\", coverage: 0.45),
         time: Time(dt: 1e-5, duration: 1.0))"
    );
    let mut s = sim(&text);
    let weight: f64 = (0..s.state.n())
        .map(|a| s.model.species[s.state.species[a] as usize].mass * 9.81)
        .sum();
    for _ in 0..60_000 {
        s.step(false);
    }
    let ke = s.state.kinetic_energy(&s.model);
    assert!(ke < 1e-7, "column settled: KE = {ke}");
    let mut sum = 0.0;
    let n = 5000;
    for _ in 0..n {
        s.step(false);
        let walls: f64 = s.forces.wall_reaction.iter().map(|f| f.y).sum();
        sum += -(s.forces.glued_reaction.y + walls);
    }
    let base = sum / n as f64;
    assert!(
        (base - weight).abs() < 1e-3 * weight,
        "base force {base} N, weight {weight} N"
    );
}
