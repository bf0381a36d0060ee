//! Rolling resistance (`contact.rolling`), closed form: a sphere (m, R) rolling without
//! slip on a flat wall with v0 and ω = v0/R decelerates at the model's rate and stops where
//! the formula says.
//!
//! Constant torque (LIGGGHTS `rolling_friction cdt`): |τ_r| = μ_r R* |F_n| with R* = R and
//! F_n = m g; with friction holding the rolling (m a = F_t, (2/5) m R² α = −F_t R − τ_r,
//! a = R α) the deceleration is a = −(5/7) μ_r g, the stop comes at t = v0/|a| after
//! d = v0²/(2|a|).
//!
//! Tolerances: velocity Verlet integrates a constant deceleration exactly, and the stop is
//! interpolated within one step (1e-5 s of 0.14 s, the distance error at v ≈ 0 is below
//! |a| dt² = 7e-11 m). What differs from the closed form is F_n − m g (the damped normal
//! oscillation of a sphere placed at its static overlap) and the tangential spring's give
//! (ξ = F_t/k_t(δ) ≈ 3e-7 m of the 7 mm); both are below 1e-4 of the result, so 1e-3 has a
//! margin of ten. After the stop the constant torque flips with v_r each step, which moves
//! the sphere by less than 2.5 μ_r g dt² per step: it stays within 1e-6 m of where it
//! stopped.

mod common;
use common::*;

#[test]
fn constant_torque_sphere_on_a_plane_decelerates_at_five_sevenths_mu_r_g_and_stops_there() {
    let (d, rho, g, mu_r, v0) = (0.005f64, 2500.0f64, 9.81f64, 0.1f64, 0.1f64);
    let r = d / 2.0;
    let m = rho * std::f64::consts::PI * d.powi(3) / 6.0;
    // static overlap on a flat wall: m g = k_n sqrt(δ/(4R*)) δ with R* = r
    let delta = (m * g / 6.41e4 * (4.0 * r).sqrt()).powf(2.0 / 3.0);
    let contact = TABLE1.replace(
        "mu: 0.5)",
        &format!("mu: 0.5), rolling: ConstantTorque(mu_r: {mu_r})"),
    );
    assert!(
        contact.contains("rolling"),
        "the contact block names the rolling model"
    );
    let text = format!(
        "Scene(name: \"roll\", domain: Domain(lx: 0.1, lz: 0.1), gravity: Gravity(g: {g}, theta_deg: 0.0),
         species: [Species(name: \"s\", diameter: {d:e}, density: {rho:e})], contact: {contact},
         particles: [Particle(species: \"s\", position: (0.01, {:e}, 0.05), velocity: ({v0:e}, 0.0, 0.0),
                              omega: (0.0, 0.0, {:e}))],
         walls: [Wall(y: 0.0, facing: Up)], time: Time(dt: 1e-5, duration: 1.0))",
        r - delta,
        -v0 / r
    );
    let mut s = sim(&text);
    let a = 5.0 / 7.0 * mu_r * g;
    let (t_exact, d_exact) = (v0 / a, v0 * v0 / (2.0 * a));
    let dt = 1e-5;
    let (x0, _, _) = body(&s, 0);
    let (mut xp, mut vp) = (x0.x, v0);
    let mut stop = None;
    let mut v_half = None;
    for n in 1..30_000u64 {
        s.step(false);
        let (x, v, w) = body(&s, 0);
        if n == (t_exact / 2.0 / dt) as u64 {
            v_half = Some((n as f64 * dt, v.x));
            // rolling, not sliding: the contact point is at rest to the spring's give
            assert!((v.x + w.z * r).abs() < 1e-4 * v0, "slip {}", v.x + w.z * r);
        }
        if v.x <= 0.0 {
            let f = vp / (vp - v.x);
            stop = Some(((n - 1) as f64 + f) * dt);
            xp += f * (x.x - xp);
            break;
        }
        xp = x.x;
        vp = v.x;
    }
    let (t_half, v_at_half) = v_half.expect("the sphere still rolls at half the stop time");
    let v_exact = v0 - a * t_half;
    assert!(
        (v_at_half - v_exact).abs() < 1e-3 * v_exact,
        "v({t_half}) = {v_at_half}, closed form {v_exact}"
    );
    let t_stop = stop.expect("the sphere stops");
    assert!(
        (t_stop - t_exact).abs() < 1e-3 * t_exact,
        "stops at t = {t_stop}, closed form {t_exact}"
    );
    let dist = xp - x0.x;
    assert!(
        (dist - d_exact).abs() < 1e-3 * d_exact,
        "stops after {dist} m, closed form {d_exact} m"
    );
    // and stays there
    for _ in 0..2000 {
        s.step(false);
    }
    let (x, _, _) = body(&s, 0);
    assert!(
        (x.x - xp).abs() < 1e-6,
        "moved {} m after the stop",
        x.x - xp
    );
}

#[test]
fn without_rolling_resistance_the_sphere_rolls_on() {
    // the same sphere without `rolling`: no deceleration beyond the damped normal
    // oscillation's (the run's reference; rolling is off unless a scene asks)
    let (d, rho, g, v0) = (0.005f64, 2500.0f64, 9.81f64, 0.1f64);
    let r = d / 2.0;
    let m = rho * std::f64::consts::PI * d.powi(3) / 6.0;
    let delta = (m * g / 6.41e4 * (4.0 * r).sqrt()).powf(2.0 / 3.0);
    let text = format!(
        "Scene(name: \"roll\", domain: Domain(lx: 0.1, lz: 0.1), gravity: Gravity(g: {g}, theta_deg: 0.0),
         species: [Species(name: \"s\", diameter: {d:e}, density: {rho:e})], contact: {TABLE1},
         particles: [Particle(species: \"s\", position: (0.01, {:e}, 0.05), velocity: ({v0:e}, 0.0, 0.0),
                              omega: (0.0, 0.0, {:e}))],
         walls: [Wall(y: 0.0, facing: Up)], time: Time(dt: 1e-5, duration: 1.0))",
        r - delta,
        -v0 / r
    );
    let mut s = sim(&text);
    for _ in 0..10_000 {
        s.step(false);
    }
    let (_, v, _) = body(&s, 0);
    // with rolling resistance it would have lost 70 % of v0 by now
    assert!((v.x - v0).abs() < 1e-3 * v0, "v = {}", v.x);
}

#[test]
fn check_rejects_rolling_without_friction_or_with_a_bad_coefficient() {
    let dir = std::env::temp_dir().join(format!("granlift-test-{}-rolling", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = |contact: &str| {
        format!(
            "Scene(name: \"roll\", domain: Domain(lx: 0.1, lz: 0.1), gravity: Gravity(g: 9.81, theta_deg: 0.0),
             species: [Species(name: \"s\", diameter: 5e-3, density: 2500.0)], contact: {contact},
             particles: [Particle(species: \"s\", position: (0.01, 0.0025, 0.05))],
             walls: [Wall(y: 0.0, facing: Up)], time: Time(dt: 1e-5, duration: 0.1))"
        )
    };
    let cases = [
        (
            "Contact(normal: Hertz(k_n: 6.41e4), damping: Eq8(gamma_n: 23.01), tangential: Frictionless, \
             rolling: ConstantTorque(mu_r: 0.1))"
                .to_string(),
            "rolling resistance needs friction",
        ),
        (
            TABLE1.replace("mu: 0.5)", "mu: 0.5), rolling: ConstantTorque(mu_r: -0.1)"),
            "contact.rolling.mu_r",
        ),
        (
            TABLE1.replace("mu: 0.5)", "mu: 0.5), rolling: ConstantTorque(mu: 0.1)"),
            "unknown field `mu`",
        ),
        (
            TABLE1.replace(
                "mu: 0.5)",
                "mu: 0.5), rolling: Sds(k_r: -1.0, gamma_r: 0.1, mu_r: 0.1)",
            ),
            "contact.rolling.k_r",
        ),
    ];
    for (k, (contact, expect)) in cases.iter().enumerate() {
        let path = dir.join(format!("bad{k}.ron"));
        std::fs::write(&path, scene(contact)).unwrap();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_granlift"))
            .arg("check")
            .arg(&path)
            .output()
            .expect("granlift runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "case {k} accepted");
        assert!(err.contains(expect), "case {k}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two touching spheres with relative spin (the sphere–sphere path, the SIMD batch): the
/// rolling torques are equal and opposite, of magnitude μ_r R* |F_n|, against the relative
/// spin; nothing else changes (forces and the tangential torques are those of the same scene
/// without `rolling`).
#[test]
fn sphere_pair_rolling_torques_are_equal_opposite_and_mu_r_rstar_fn() {
    let (d, mu_r, w) = (0.005f64, 0.2f64, 10.0f64);
    let delta = 2e-5;
    let scene = |contact: &str| {
        format!(
            "Scene(name: \"pair\", domain: Domain(lx: 0.1, lz: 0.1), gravity: Gravity(g: 0.0, theta_deg: 0.0),
             species: [Species(name: \"s\", diameter: {d:e}, density: 2500.0)], contact: {contact},
             particles: [Particle(species: \"s\", position: ({:e}, 0.05, 0.05), omega: (0.0, 0.0, {w:e})),
                         Particle(species: \"s\", position: ({:e}, 0.05, 0.05))],
             walls: [Wall(y: 0.0, facing: Up)], time: Time(dt: 1e-5, duration: 0.1))",
            0.05 + (d - delta) / 2.0,
            0.05 - (d - delta) / 2.0
        )
    };
    let with = TABLE1.replace(
        "mu: 0.5)",
        &format!("mu: 0.5), rolling: ConstantTorque(mu_r: {mu_r})"),
    );
    let (a, b) = (sim(&scene(&with)), sim(&scene(TABLE1)));
    let (sa, sb) = (slot(&a, 0), slot(&a, 1));
    assert_eq!((sa, sb), (slot(&b, 0), slot(&b, 1)));
    // forces: the same bits (rolling resistance adds torques only)
    assert_eq!(a.state.f[sa], b.state.f[sa]);
    assert_eq!(a.state.f[sb], b.state.f[sb]);
    let fn_abs = a.state.f[sa].x.abs();
    assert!(fn_abs > 0.0, "the spheres touch");
    let (ta, tb) = (a.state.t[sa] - b.state.t[sa], a.state.t[sb] - b.state.t[sb]);
    // R* = d/4; n = +x from sphere 1 to sphere 0, v_r = R* ω × n along +y, F_r along −y,
    // τ_0 = R* n × F_r along −z (against ω_0 = +z); round-off of the subtraction ~1e-16
    let expect = mu_r * d / 4.0 * fn_abs;
    assert!(
        (ta.z + expect).abs() < 1e-9 * expect,
        "τ_0 = {ta}, expected −{expect} z"
    );
    assert!(ta.x.abs() < 1e-12 * expect && ta.y.abs() < 1e-12 * expect);
    assert!(
        (ta + tb).length() < 1e-12 * expect,
        "τ_0 + τ_1 = {}",
        ta + tb
    );
}
