//! Coarse graining (Eq. 10–11) against closed forms and identities.
//!
//! 1. A settled column at θ = 0: σ_yy from CG equals the weight of the material above per unit
//!    area within 1 % for w ≥ d_p, away from base and surface (paper Fig. 3a), and vanishes
//!    above the surface. In static equilibrium the y momentum balance makes σ_yy(y) exactly the
//!    weight above; the spherical average of a linear field is its centre value, so the only
//!    error is sampling, and the column's breathing: its lowest elastic mode (period ≈ 37 ms)
//!    is only lightly damped by the contact dashpots (damping ratio ≈ ζ_contact ω_1/ω_contact
//!    ≈ 0.02), so after 1 s of settling σ_yy is averaged over 40 snapshots spread over 0.1 s
//!    (several periods) and 576 centres per height (measured deviation: ≤ 0.2 %).
//! 2. Two particles pressed with a known force, a CG sphere that contains the branch vector,
//!    cuts it, or misses it: exact values; a particle moving at constant velocity has zero
//!    kinetic stress and T.
//! 3. The volume integral of the contact stress over all CG centres equals Σ f ⊗ r of all
//!    contacts (∫ L_in(c) dV_c = L V_w for every segment); midpoint integration on a grid of
//!    spacing h converges like h², 1 % at the grid used.
//! 4. Galilean invariance of T and σ; a prescribed set of velocities gives its T exactly.

#![allow(clippy::needless_range_loop)]

mod common;
use common::*;
use glam::DVec3;
use granlift::probe::coarse_grain::{CgContact, CgFrame, CgParticle};
use granlift::probe::frame::frame_of;
use granlift::probe::slab::SlabAccumulator;
use std::f64::consts::PI;

fn frame(particles: Vec<CgParticle>, contacts: Vec<CgContact>) -> CgFrame {
    let mut f = CgFrame {
        lx: 1.0,
        lz: 1.0,
        particles,
        contacts,
        ..Default::default()
    };
    f.prepare();
    f
}

fn still(x: DVec3, v: DVec3) -> CgParticle {
    CgParticle {
        x,
        radius: 0.05,
        mass: 2.0,
        v,
        kinetic: true,
    }
}

#[test]
fn pressed_pair_closed_forms() {
    // particles at (0.4, 0.5, 0.5) and (0.5, 0.5, 0.5), branch r = x_a − x_b = (−0.1, 0, 0);
    // a compressive force on a from b along r: f = 3 N (−1, 0, 0)
    let a = DVec3::new(0.4, 0.5, 0.5);
    let b = DVec3::new(0.5, 0.5, 0.5);
    let k = CgContact {
        a,
        r: a - b,
        f: DVec3::new(-3.0, 0.0, 0.0),
    };
    let f = frame(vec![still(a, DVec3::ZERO), still(b, DVec3::ZERO)], vec![k]);
    // the sphere contains the whole branch: σ_xx = f_x r_x / V_w = 0.3 / V_w
    let w = 0.2;
    let vw = 4.0 / 3.0 * PI * w * w * w;
    let v = f.at(DVec3::new(0.45, 0.5, 0.5), w);
    assert!((v.contact[0][0] - 0.3 / vw).abs() < 1e-12 * (0.3 / vw));
    assert_eq!(v.contact[1][1], 0.0);
    assert!(v.pressure() > 0.0, "compression is positive");
    // a sphere centred on b with w = 0.05 cuts the branch in half
    let w2 = 0.05;
    let v = f.at(b, w2);
    let vw2 = 4.0 / 3.0 * PI * w2 * w2 * w2;
    assert!((v.contact[0][0] - 0.5 * 0.3 / vw2).abs() < 1e-12 * (0.3 / vw2));
    // a sphere that misses the branch
    let v = f.at(DVec3::new(0.45, 0.8, 0.5), 0.1);
    assert_eq!(v.contact[0][0], 0.0);
    // across the periodic boundary: the same pair shifted by −0.45 in x straddles x = 0
    let a2 = DVec3::new(0.95, 0.5, 0.5);
    let b2 = DVec3::new(0.05, 0.5, 0.5);
    let k2 = CgContact {
        a: a2,
        r: DVec3::new(-0.1, 0.0, 0.0),
        f: DVec3::new(-3.0, 0.0, 0.0),
    };
    let f2 = frame(
        vec![still(a2, DVec3::ZERO), still(b2, DVec3::ZERO)],
        vec![k2],
    );
    let v = f2.at(DVec3::new(0.0, 0.5, 0.5), w);
    assert!((v.contact[0][0] - 0.3 / vw).abs() < 1e-12 * (0.3 / vw));
    // one particle moving at a constant velocity: no kinetic stress, no temperature
    let f3 = frame(vec![still(a, DVec3::new(1.5, -2.0, 0.3))], vec![]);
    let v = f3.at(a, 0.1);
    assert_eq!(v.n, 1);
    assert!(v.temperature.abs() < 1e-30 && v.kinetic.iter().flatten().all(|x| x.abs() < 1e-25));
    // solid fraction: a particle of radius 0.05 fully inside a sphere of 0.1
    assert!((v.phi - 0.125).abs() < 1e-14);
}

#[test]
fn contact_stress_integrates_to_the_virial() {
    // random contacts in the middle of a unit box (periodic in x, z)
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut contacts = vec![];
    let mut virial = [[0.0; 3]; 3];
    for _ in 0..40 {
        let a = DVec3::new(rnd(), 0.3 + 0.4 * rnd(), rnd());
        let r = DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 0.2;
        let f = DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5);
        let (fa, ra) = ([f.x, f.y, f.z], [r.x, r.y, r.z]);
        for i in 0..3 {
            for j in 0..3 {
                virial[i][j] += fa[i] * ra[j];
            }
        }
        contacts.push(CgContact { a, r, f });
    }
    let fr = frame(vec![], contacts);
    let (w, n) = (0.1, 40usize);
    let h = 1.0 / n as f64;
    let mut integral = [[0.0; 3]; 3];
    for ix in 0..n {
        for iy in 0..n {
            for iz in 0..n {
                let c = DVec3::new(
                    (ix as f64 + 0.5) * h,
                    (iy as f64 + 0.5) * h,
                    (iz as f64 + 0.5) * h,
                );
                let v = fr.at(c, w);
                for i in 0..3 {
                    for j in 0..3 {
                        integral[i][j] += v.contact[i][j] * h * h * h;
                    }
                }
            }
        }
    }
    let scale = virial.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (integral[i][j] - virial[i][j]).abs() < 0.01 * scale,
                "{i}{j}: {} vs {}",
                integral[i][j],
                virial[i][j]
            );
        }
    }
}

#[test]
fn temperature_is_galilean_invariant_and_exact() {
    let vs = [
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(-1.0, 0.5, 0.0),
        DVec3::new(0.0, -0.5, 2.0),
        DVec3::new(0.3, 0.1, -2.0),
    ];
    let pos = [
        DVec3::new(0.5, 0.5, 0.5),
        DVec3::new(0.52, 0.5, 0.5),
        DVec3::new(0.5, 0.53, 0.5),
        DVec3::new(0.5, 0.5, 0.47),
    ];
    let make = |shift: DVec3| {
        frame(
            (0..4).map(|k| still(pos[k], vs[k] + shift)).collect(),
            vec![],
        )
    };
    let a = make(DVec3::ZERO).at(DVec3::new(0.5, 0.5, 0.5), 0.1);
    let b = make(DVec3::new(3.0, -7.0, 11.0)).at(DVec3::new(0.5, 0.5, 0.5), 0.1);
    // the prescribed velocities: mean ū, T = (1/3N) Σ m |u − ū|²
    let mean = vs.iter().copied().sum::<DVec3>() / 4.0;
    let t = vs
        .iter()
        .map(|v| 2.0 * (*v - mean).length_squared())
        .sum::<f64>()
        / 12.0;
    assert!((a.temperature - t).abs() < 1e-14 * t);
    assert!((b.temperature - t).abs() < 1e-12 * t);
    for i in 0..3 {
        for j in 0..3 {
            assert!((a.kinetic[i][j] - b.kinetic[i][j]).abs() < 1e-11 * a.kinetic[0][0].abs());
        }
    }
}

#[test]
fn static_column_sigma_yy_is_the_weight_above() {
    let text = format!(
        "Scene(name: \"column\", seed: 5, domain: Domain(lx: 0.04, lz: 0.04), gravity: Gravity(g: 9.81, theta_deg: 0.0),
         species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0), Species(name: \"base\", diameter: 0.01, density: 2500.0)],
         contact: {TABLE1}, bed: Bed(species: \"bed\", count: 1200, packing: Packing(speed: 0.0)),
         base: RoughBase(species: \"base\", coverage: 0.45),
         time: Time(dt: 1e-5, duration: 1.0))"
    );
    let mut s = sim(&text);
    for _ in 0..100_000 {
        s.step(false);
    }
    let mut slab = SlabAccumulator::for_state(0.0025, &s.state, 0.0);
    let heights = [0.04, 0.05, 0.06];
    let ws = [0.005, 0.01];
    let (mut syy, mut syy_above) = ([[0.0; 3]; 2], 0.0);
    let snapshots = 40;
    for _ in 0..snapshots {
        // 0.1 s in all: several periods of the column's breathing mode
        for _ in 0..250 {
            s.step(false);
        }
        s.step(true);
        slab.sample(&s.state, &s.model, s.time(), -9.81);
        let f = frame_of(&s);
        for (q, &w) in ws.iter().enumerate() {
            for (k, &y) in heights.iter().enumerate() {
                for c in granlift::probe::cg_profiles::plane_grid(24, 0.04, 0.04, y) {
                    syy[q][k] += f.at(c, w).stress()[1][1] / (576 * snapshots) as f64;
                }
            }
        }
        for c in granlift::probe::cg_profiles::plane_grid(8, 0.04, 0.04, 0.2) {
            syy_above += f.at(c, 0.005).stress()[1][1];
        }
    }
    let rows = slab.rows(0.04 * 0.04);
    let (h_c, _) = granlift::probe::slab::surface_and_bulk(&rows, 0.0, 0.005).unwrap();
    assert!(
        h_c > heights[2] + 5.0 * 0.005,
        "surface {h_c} above the probed heights"
    );
    for (k, &y) in heights.iter().enumerate() {
        // weight above y, interpolated between bin centres
        let i = rows.iter().position(|r| r.y >= y).unwrap();
        let (a, b) = (rows[i - 1], rows[i]);
        let wa = a.weight_above + (y - a.y) / (b.y - a.y) * (b.weight_above - a.weight_above);
        for (q, w) in ws.iter().enumerate() {
            eprintln!(
                "w {w} y {y}: CG σ_yy = {} Pa, weight above = {wa} Pa",
                syy[q][k]
            );
            assert!(
                (syy[q][k] - wa).abs() < 0.01 * wa,
                "w = {w}, y = {y}: CG σ_yy = {} Pa, weight above = {wa} Pa",
                syy[q][k]
            );
        }
    }
    assert_eq!(syy_above, 0.0, "no stress above the surface");
}
