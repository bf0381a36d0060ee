//! Binary head-on collisions with Table 1 against `tests/reference/contact_reference.json`
//! (computed independently from Eq. (8) with scipy, and with a separate velocity-Verlet
//! stepping loop written like LAMMPS' `fix nve/sphere`).
//!
//! Tolerances:
//! - Started exactly at touch, granlift's step is the reference's velocity-Verlet step, so
//!   restitution and contact time must agree to rounding: 1e-7 in e, 1e-10 s in t_c.
//! - Started at an arbitrary phase within a step, e must lie inside the reference's 64-phase
//!   scan [e_min, e_max] (the velocity-Verlet spread, ±3e-3 at dt = 1e-5 s) widened by 1e-6,
//!   and t_c inside [t_min, t_max] widened by 1e-8 s.
//! - At dt = 1e-6 s, e must be within the 16-phase scan at that dt (±3e-4), which shows the
//!   convergence to the exact e = 0.880034.

mod common;
use common::*;
use glam::DVec3;

#[derive(Clone, Copy)]
enum Kind {
    BedBed,
    BedGlued,
    IntruderBed,
}

/// Run one collision; returns (e, t_c, max overlap).
fn collide(kind: Kind, v0: f64, dt: f64, phase: f64) -> (f64, f64, f64) {
    let (da, db) = match kind {
        Kind::BedBed => (0.005, 0.005),
        Kind::BedGlued => (0.005, 0.01),
        Kind::IntruderBed => (0.04, 0.005),
    };
    let (ra, rb) = (da / 2.0, db / 2.0);
    let m = |d: f64| 2500.0 * std::f64::consts::PI * d * d * d / 6.0;
    let (ma, mb) = (m(da), m(db));
    let gap = (1.0 - phase) * v0 * dt;
    let xa = 0.15;
    let xb = xa + ra + rb + gap;
    let (va, vb, b_text) = match kind {
        Kind::BedGlued => (
            v0,
            0.0,
            format!("glued: [Glued(species: \"b\", position: ({xb:e}, 0.1, 0.15))],"),
        ),
        _ => (
            v0 * mb / (ma + mb),
            -v0 * ma / (ma + mb),
            format!(
                "particles: [Particle(species: \"a\", position: ({xa:e}, 0.1, 0.15), velocity: ({:e}, 0.0, 0.0)), Particle(species: \"b\", position: ({xb:e}, 0.1, 0.15), velocity: ({:e}, 0.0, 0.0))],",
                v0 * mb / (ma + mb),
                -v0 * ma / (ma + mb)
            ),
        ),
    };
    let a_text = match kind {
        Kind::BedGlued => format!(
            "particles: [Particle(species: \"a\", position: ({xa:e}, 0.1, 0.15), velocity: ({va:e}, 0.0, 0.0))],"
        ),
        _ => String::new(),
    };
    let _ = vb;
    let text = format!(
        "Scene(name: \"collision\", domain: Domain(lx: 0.3, lz: 0.3), gravity: Gravity(g: 0.0, theta_deg: 0.0),
         species: [Species(name: \"a\", diameter: {da:e}, density: 2500.0), Species(name: \"b\", diameter: {db:e}, density: 2500.0)],
         contact: {TABLE1}, {a_text} {b_text}
         time: Time(dt: {dt:e}, duration: 1.0), neighbour: Neighbour(skin: 0.0005))"
    );
    let mut s = sim(&text);
    let glued = matches!(kind, Kind::BedGlued);
    let rel = |s: &granlift::sim::Sim| -> (f64, f64) {
        let (x0, v0_, _) = body(s, 0);
        let (x1, v1) = if glued {
            (s.state.glued.x[0], DVec3::ZERO)
        } else {
            let (x, v, _) = body(s, 1);
            (x, v)
        };
        (ra + rb - (x1 - x0).length(), (v0_ - v1).x)
    };
    let (mut d_prev, _) = rel(&s);
    let mut t_touch = None;
    let mut dmax: f64 = 0.0;
    for n in 1..200_000u64 {
        s.step(false);
        let (d, vrel) = rel(&s);
        dmax = dmax.max(d);
        if t_touch.is_none() && d > 0.0 && d_prev <= 0.0 {
            t_touch = Some((n - 1) as f64 * dt + dt * (-d_prev) / (d - d_prev));
        }
        if t_touch.is_some() && d <= 0.0 && d_prev > 0.0 {
            let t_sep = (n - 1) as f64 * dt + dt * d_prev / (d_prev - d);
            return (-vrel / v0, t_sep - t_touch.unwrap_or(0.0), dmax);
        }
        d_prev = d;
    }
    panic!("no separation");
}

fn pair_ref(name: &str) -> serde_json::Value {
    let r = reference("contact_reference.json");
    r["pairs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["pair"] == name && p["reading"] == "A")
        .unwrap()
        .clone()
}

fn check_pair(kind: Kind, name: &str) {
    let p = pair_ref(name);
    for row in p["by_speed"].as_array().unwrap() {
        let v0 = row["v0_m_per_s"].as_f64().unwrap();
        let f = |k: &str, q: &str| row[k][q].as_f64().unwrap();
        // at touch (phase 1 - 1e-6: a gap of 1e-6 v0 dt keeps rounding from starting the contact
        // early; |de/dphase| < 0.01 from the phase scan, so this shifts e by < 1e-8):
        // the reference stepping, to rounding
        let (e, tc, _) = collide(kind, v0, 1e-5, 1.0 - 1e-6);
        assert!(
            (e - f("velocity_verlet_dt_1e-5", "e")).abs() < 1e-7,
            "{name} v0={v0}: e = {e}"
        );
        assert!(
            (tc - f("velocity_verlet_dt_1e-5", "t_contact")).abs() < 1e-10,
            "{name} v0={v0}: t_c = {tc}"
        );
        // arbitrary phases: inside the reference phase scan
        for phase in [0.137, 0.61, 0.93] {
            let (e, tc, dmax) = collide(kind, v0, 1e-5, phase);
            let scan = &row["velocity_verlet_phase_scan_dt_1e-5"];
            let g = |q: &str| scan[q].as_f64().unwrap();
            assert!(
                e >= g("e_min") - 1e-6 && e <= g("e_max") + 1e-6,
                "{name} v0={v0} phase {phase}: e = {e}"
            );
            assert!(
                tc >= g("t_contact_min") - 1e-8 && tc <= g("t_contact_max") + 1e-8,
                "{name} v0={v0}: t_c = {tc}"
            );
            let dref = row["delta_max_m"].as_f64().unwrap();
            assert!(
                (dmax - dref).abs() < 0.01 * dref,
                "{name} v0={v0}: δmax = {dmax}, exact {dref}"
            );
        }
        // convergence: dt = 1e-6
        let (e6, _, _) = collide(kind, v0, 1e-6, 0.42);
        let scan = &row["velocity_verlet_phase_scan_dt_1e-6"];
        assert!(
            e6 >= scan["e_min"].as_f64().unwrap() - 1e-6
                && e6 <= scan["e_max"].as_f64().unwrap() + 1e-6,
            "{name} v0={v0}: e(dt=1e-6) = {e6}"
        );
        assert!(
            (e6 - 0.8800343807891734).abs() < 1e-3,
            "exact restitution within the dt=1e-6 spread"
        );
    }
}

#[test]
fn bed_on_bed() {
    check_pair(Kind::BedBed, "bed-bed");
}

#[test]
fn bed_on_glued_base_sphere() {
    check_pair(Kind::BedGlued, "base-bed");
}

#[test]
fn intruder_d8_on_bed() {
    check_pair(Kind::IntruderBed, "intruder-bed D=8");
}
