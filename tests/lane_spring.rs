//! The lane spring of the tether (`intruder.k_z`): F_z = −k_z (z − z0) e_z with z − z0 the
//! minimum image in the periodic box, z0 the z of the insertion; x and the rotation free.
//!
//! Closed form: a lone intruder (no bed, so no contact) displaced by A in z from its lane
//! moves as z − z0 = A cos(ω t), ω = sqrt(k_z / m), whatever the spring in y does, and never
//! moves in x. The swing here crosses the periodic boundary at z = 0, so the minimum image
//! is exercised. Tolerance: velocity Verlet's phase error after time t is (ω dt)² ω t / 24
//! (≈ 2e-5 rad after the two periods run here, dt = 1e-5 s, ω ≈ 247 rad/s), so the
//! trajectory agrees with the cosine to 1e-4 A; a wrong sign, a missing image or a spring on
//! the wrong coordinate is off by order A.

mod common;

use granlift::sim::Sim;
use std::process::Command;

const LX: f64 = 0.07;
const Z0: f64 = 0.002;
const K_Z: f64 = 80.0;

fn lone(k_z: &str) -> String {
    format!(
        "Scene(name: \"lone\", seed: 1, domain: Domain(lx: {LX}, lz: {LX}), gravity: Gravity(g: 9.81, theta_deg: 0.0),
         species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0)], contact: {},
         intruder: Intruder(diameter: 0.01, density: 2500.0, y0: 0.06, k_s: 80.0, z: Some({Z0}){k_z}),
         time: Time(dt: 1e-5, duration: 1.0))",
        common::TABLE1
    )
}

/// Minimum image of z − z0 in a box of period LX.
fn dz(z: f64) -> f64 {
    let d = z - Z0;
    d - LX * (d / LX).round()
}

fn displaced(text: &str, a: f64) -> Sim {
    let mut sim = common::sim(text);
    let s = common::slot(&sim, 0);
    sim.state.kin[s].x.z += a;
    granlift::sim::schedule::prime(&mut sim);
    sim
}

#[test]
fn a_lone_intruder_on_its_lane_spring_swings_as_the_cosine() {
    let a = 0.004; // 0.8 d_p: from z = 6 mm through z = 0 to z = 68 mm (−2 mm) and back
    let mut sim = displaced(&lone(&format!(", k_z: Some({K_Z})")), a);
    let m = 2500.0 * std::f64::consts::PI / 6.0 * 0.01f64.powi(3);
    let omega = (K_Z / m).sqrt();
    let dt = sim.model.dt;
    let period_steps = (2.0 * std::f64::consts::PI / omega / dt).round() as u64;
    let x_start = common::body(&sim, 0).0.x;
    let (mut worst, mut crossed) = (0.0f64, false);
    for k in 1..=2 * period_steps {
        sim.step(false);
        let (x, _, _) = common::body(&sim, 0);
        let t = k as f64 * dt;
        let want = a * (omega * t).cos();
        worst = worst.max((dz(x.z) - want).abs());
        crossed |= dz(x.z) < -Z0; // beyond the boundary at z = 0
        assert_eq!(
            x.x, x_start,
            "the lane spring moved the intruder in x at step {k}"
        );
    }
    assert!(crossed, "the swing did not cross the periodic boundary");
    assert!(
        worst < 1e-4 * a,
        "largest deviation from A cos(ω t): {worst:e} m (A = {a} m, ω = {omega} rad/s)"
    );
}

#[test]
fn without_a_lane_spring_z_is_free() {
    // displaced the same way, no k_z: no force in z, so the intruder stays where it was put
    let mut sim = displaced(&lone(""), 0.004);
    let z_start = common::body(&sim, 0).0.z;
    for _ in 0..5000 {
        sim.step(false);
    }
    let (x, v, _) = common::body(&sim, 0);
    assert_eq!(v.z, 0.0);
    assert_eq!(x.z, z_start);
}

fn check(text: &str) -> (i32, String) {
    let dir = std::env::temp_dir().join(format!("granlift-lane-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("lane.ron");
    std::fs::write(&p, text).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .arg("check")
        .arg(&p)
        .output()
        .expect("granlift starts");
    std::fs::remove_dir_all(&dir).unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_negative_or_non_finite_lane_spring_is_an_error_at_its_field() {
    for bad in ["-1.0", "0.0", "1e300", "NaN", "inf"] {
        let (code, err) = check(&lone(&format!(", k_z: Some({bad})")));
        assert_eq!(code, 2, "k_z = {bad}: exit {code}, {err}");
        assert!(
            err.contains("intruder.k_z") && err.contains("lane spring"),
            "k_z = {bad}: {err}"
        );
    }
    assert_eq!(check(&lone(&format!(", k_z: Some({K_Z})"))).0, 0);
}

fn run_tether(name: &str, extra: &[&str]) -> (Vec<String>, Vec<String>, Vec<Vec<f64>>) {
    let out = std::env::temp_dir().join(format!("granlift-lane-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut args = vec![
        "run",
        "scenes/tests/resume.ron",
        "--set",
        "time.duration=0.15",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ];
    args.extend(extra);
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(&args)
        .output()
        .expect("granlift starts");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("tether.csv")).unwrap();
    std::fs::remove_dir_all(&out).unwrap();
    let comments: Vec<String> = text
        .lines()
        .filter(|l| l.starts_with('#'))
        .map(String::from)
        .collect();
    let mut data = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<String> = data.next().unwrap().split(',').map(String::from).collect();
    let rows = data
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect();
    (comments, head, rows)
}

/// A real run of a 2 × 2 lattice on lane springs (the 1500-particle resume scene, d_I = 2
/// d_p): tether.csv gains each intruder's lane offset and force, F_z = −k_z dz to the printed
/// digits, and the offsets stay a small fraction of d_p (k_z dz balances the lateral contact
/// forces, of order m_I g); without k_z the file has none of these columns.
#[test]
fn a_lattice_on_lane_springs_records_each_lane_offset_and_force() {
    let lattice = "intruder.lattice=Some(IntruderLattice(nx: 2, nz: 2))";
    let (comments, head, rows) = run_tether(
        "lanes",
        &["--set", lattice, "--set", "intruder.k_z=Some(80.0)"],
    );
    assert!(
        comments
            .iter()
            .any(|c| c.contains("F_z = -k_z (z - z0)") && c.contains("k_z = 80 N/m")),
        "{comments:?}"
    );
    let col = |n: &str| {
        head.iter()
            .position(|h| h == n)
            .unwrap_or_else(|| panic!("no {n} in {head:?}"))
    };
    assert!(rows.len() > 50);
    let d_p = 0.005;
    for k in 1..=4 {
        let (dz, f) = (col(&format!("dz_m_{k}")), col(&format!("lane_force_n_{k}")));
        for r in &rows {
            assert!(
                (r[f] + 80.0 * r[dz]).abs() <= 1e-5 * r[f].abs().max(1e-9),
                "F_z = -k_z dz: {r:?}"
            );
            assert!(
                r[dz].abs() < 0.5 * d_p,
                "intruder {k} left its lane: dz = {}",
                r[dz]
            );
        }
    }
    let (_, head, _) = run_tether("free", &["--set", lattice]);
    assert!(
        !head
            .iter()
            .any(|h| h.starts_with("dz_m") || h.starts_with("lane_force")),
        "{head:?}"
    );
}
