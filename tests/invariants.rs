//! Invariants, over random configurations (proptest):
//! - Newton's third law: in a periodic box without gravity or walls the contact forces sum
//!   to zero, and the total momentum stays constant over many steps.
//! - Periodic images: a pair straddling the x or z boundary gets the same force and torques
//!   as the same pair shifted inside the box.
//! - The rough base: every overlapping (particle, glued sphere) pair and every particle
//!   overlapping the plate, found here by brute force over all pairs and images, is a glued
//!   or wall contact of the force pass (whose glued and most wall pairs are evaluated block
//!   by block; those of particles touching a large sphere in the serial pass), and the
//!   particles' forces balance the base's and the plate's reactions.
//!
//! - Contact histories across a list rebuild: carried by slot through the re-sort (the
//!   ordinary rebuild) they come out exactly as carried by particle id (the path of
//!   insertion and checkpoint restore), bit for bit.
//!
//! Tolerances are rounding: forces are summed from O(100) terms of similar size, so the sum
//! is zero to ~1e-13 of Σ|F|; positions near the boundary carry 1 ulp of the box length
//! (~1e-18 m) against overlaps of ≥ 1e-6 m, so forces agree to ~1e-10 relative.

mod common;
use common::*;
use glam::DVec3;
use proptest::prelude::*;

/// Position, velocity and angular velocity components of one particle.
type P9 = (f64, f64, f64, f64, f64, f64, f64, f64, f64);

fn gas_scene(parts: &[P9], large: bool) -> String {
    let mut ps = String::new();
    for (k, p) in parts.iter().enumerate() {
        let sp = if large && k == 0 { "big" } else { "bed" };
        ps += &format!(
            "Particle(species: \"{sp}\", position: ({:e}, {:e}, {:e}), velocity: ({:e}, {:e}, {:e}), omega: ({:e}, {:e}, {:e})),",
            p.0, p.1, p.2, p.3, p.4, p.5, p.6, p.7, p.8
        );
    }
    format!(
        "Scene(name: \"gas\", domain: Domain(lx: 0.03, lz: 0.03), gravity: Gravity(g: 0.0, theta_deg: 0.0),
         species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0), Species(name: \"big\", diameter: 0.012, density: 2500.0)],
         contact: {TABLE1}, particles: [{ps}],
         time: Time(dt: 1e-6, duration: 1.0), neighbour: Neighbour(skin: 0.002, block: 64))"
    )
}

/// Particles (species "bed") placed among the glued spheres of a rough base, no gravity,
/// force blocks of 64 particles; with `big`, a 12 mm sphere resting on the plate among them.
fn base_scene(parts: &[P9], big: bool) -> String {
    let mut ps: String = parts
        .iter()
        .map(|p| {
            format!(
                "Particle(species: \"bed\", position: ({:e}, {:e}, {:e}), velocity: ({:e}, {:e}, {:e}), omega: ({:e}, {:e}, {:e})),",
                p.0, p.1, p.2, p.3, p.4, p.5, p.6, p.7, p.8
            )
        })
        .collect();
    if big {
        ps += "Particle(species: \"big\", position: (0.015, 0.0059, 0.015)),";
    }
    format!(
        "Scene(name: \"base\", seed: 3, domain: Domain(lx: 0.03, lz: 0.03), gravity: Gravity(g: 0.0, theta_deg: 0.0),
         species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0), Species(name: \"base\", diameter: 0.01, density: 2500.0),
                   Species(name: \"big\", diameter: 0.012, density: 2500.0)],
         contact: {TABLE1}, particles: [{ps}], base: RoughBase(species: \"base\", coverage: 0.45),
         time: Time(dt: 1e-6, duration: 1.0), neighbour: Neighbour(skin: 0.002, block: 64))"
    )
}

fn momentum(s: &granlift::sim::Sim) -> (DVec3, f64) {
    let mut p = DVec3::ZERO;
    let mut scale = 0.0;
    for a in 0..s.state.n() {
        let m = s.model.species[s.state.species[a] as usize].mass;
        p += s.state.kin[a].v * m;
        scale += m * s.state.kin[a].v.length();
    }
    (p, scale)
}

prop_compose! {
    fn near_base()(x in 0.0..0.03f64, y in 0.002..0.014f64, z in 0.0..0.03f64,
                   vx in -1.0..1.0f64, vy in -1.0..1.0f64, vz in -1.0..1.0f64,
                   w in -200.0..200.0f64)
                  -> P9 {
        (x, y, z, vx, vy, vz, w, -w, 0.5 * w)
    }
}

prop_compose! {
    fn particle()(x in 0.0..0.03f64, y in 0.0..0.02f64, z in 0.0..0.03f64,
                  vx in -1.0..1.0f64, vy in -1.0..1.0f64, vz in -1.0..1.0f64,
                  wx in -200.0..200.0f64, wy in -200.0..200.0f64, wz in -200.0..200.0f64)
                 -> P9 {
        (x, y, z, vx, vy, vz, wx, wy, wz)
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    #[test]
    fn forces_sum_to_zero_and_momentum_is_conserved(parts in proptest::collection::vec(particle(), 60..120), large in any::<bool>()) {
        let mut s = sim(&gas_scene(&parts, large));
        let mut sum = DVec3::ZERO;
        let mut mag = 0.0;
        for a in 0..s.state.n() {
            sum += s.state.f[a];
            mag += s.state.f[a].length();
        }
        prop_assert!(sum.length() <= 1e-13 * mag.max(1e-30), "ΣF = {sum:?}, Σ|F| = {mag}");
        let (p0, scale) = momentum(&s);
        for _ in 0..200 {
            s.step(false);
        }
        let (p1, _) = momentum(&s);
        prop_assert!((p1 - p0).length() <= 1e-12 * scale, "P0 = {p0:?}, P1 = {p1:?}");
    }

    #[test]
    fn a_pair_across_the_boundary_feels_the_same_force(
        dx in -0.0049..0.0049f64, dy in -0.0049..0.0049f64, dz in -0.0049..0.0049f64,
        vx in -1.0..1.0f64, vz in -1.0..1.0f64, w in -100.0..100.0f64,
        across_x in any::<bool>(), steps in 1usize..30,
    ) {
        let d = DVec3::new(dx, dy, dz);
        prop_assume!(d.length() > 0.003 && d.length() < 0.0049);
        let run = |centre: DVec3| {
            let a = centre - d * 0.5;
            let b = centre + d * 0.5;
            let wrap = |v: f64| v.rem_euclid(0.03);
            let parts = vec![
                (wrap(a.x), a.y, wrap(a.z), vx, 0.0, vz, 0.0, w, 0.0),
                (wrap(b.x), b.y, wrap(b.z), -vx, 0.0, -vz, w, 0.0, -w),
            ];
            let mut s = sim(&gas_scene(&parts, false));
            for _ in 0..steps {
                s.step(false);
            }
            let (f0, f1) = (s.state.f[slot(&s, 0)], s.state.f[slot(&s, 1)]);
            let (t0, t1) = (s.state.t[slot(&s, 0)], s.state.t[slot(&s, 1)]);
            (f0, f1, t0, t1)
        };
        let edge = if across_x { DVec3::new(0.0, 0.01, 0.015) } else { DVec3::new(0.015, 0.01, 0.0) };
        let inside = DVec3::new(0.015, 0.01, 0.015);
        let (e, i) = (run(edge), run(inside));
        let scale = i.0.length().max(i.2.length()).max(1e-12);
        for (p, q) in [(e.0, i.0), (e.1, i.1), (e.2, i.2), (e.3, i.3)] {
            prop_assert!((p - q).length() <= 1e-8 * scale, "edge {p:?} vs inside {q:?}");
        }
    }

    #[test]
    fn every_glued_or_plate_overlap_is_a_contact_and_the_base_balances_the_particles(
        parts in proptest::collection::vec(near_base(), 100..220), big in any::<bool>(),
    ) {
        use granlift::systems::contact_pass::forces::PartnerKind;
        let s = sim(&base_scene(&parts, big));
        // the force pass at the start ran with diagnostics: its glued contacts
        let mut found: Vec<(u32, u32)> = s
            .forces
            .records()
            .filter(|r| r.kind == PartnerKind::Glued)
            .map(|r| (s.state.id[r.a as usize], r.b))
            .collect();
        found.sort_unstable();
        // brute force over every particle, glued sphere and periodic image
        let (st, l) = (&s.state, 0.03);
        let mut want = vec![];
        for a in 0..st.n() {
            for g in 0..st.glued.len() {
                let rs = st.radius[a] + st.glued.radius[g];
                let d = st.kin[a].x - st.glued.x[g];
                let close = (-1..=1).any(|sx| {
                    (-1..=1).any(|sz| {
                        (d - DVec3::new(sx as f64 * l, 0.0, sz as f64 * l)).length() < rs
                    })
                });
                if close {
                    want.push((st.id[a], g as u32));
                }
            }
        }
        want.sort_unstable();
        prop_assert!(!want.is_empty() && s.lists.ss.n_blocks() > 1);
        prop_assert_eq!(found, want);
        // the plate (y = 0): every particle closer than its radius, once
        let mut found: Vec<u32> = s
            .forces
            .records()
            .filter(|r| r.kind == PartnerKind::Wall)
            .map(|r| st.id[r.a as usize])
            .collect();
        found.sort_unstable();
        let mut want: Vec<u32> = (0..st.n())
            .filter(|&a| st.kin[a].x.y > 0.0 && st.kin[a].x.y < st.radius[a])
            .map(|a| st.id[a])
            .collect();
        want.sort_unstable();
        prop_assert_eq!(found, want);
        // no gravity: the particles' forces (shares gathered) balance the base and the plate
        let mut sum = s.forces.glued_reaction;
        let mut mag = s.forces.glued_reaction.length();
        for r in &s.forces.wall_reaction {
            sum += *r;
            mag += r.length();
        }
        for a in 0..st.n() {
            sum += st.f[a];
            mag += st.f[a].length();
        }
        prop_assert!(sum.length() <= 1e-13 * mag, "ΣF + R = {sum:?}, Σ|F| = {mag}");
    }
}

prop_compose! {
    /// A jittered 5 × 5 × 4 stack above the base with random spins, moving downhill at 1–2
    /// m/s with a spread of velocities fixed by the particle index (so that within 0.02 s
    /// every case travels several cells at different speeds and the re-sorts permute the
    /// particles, however far proptest shrinks the random part).
    fn stack()(jitter in proptest::collection::vec((-0.0004..0.0004f64, -0.0004..0.0004f64, -0.1..0.1f64, -0.5..0.5f64, -0.1..0.1f64, -100.0..100.0f64), 100))
               -> Vec<P9> {
        jitter.iter().enumerate().map(|(k, &(dx, dz, dvx, vy, dvz, w))| {
            let (i, j, l) = (k % 5, (k / 5) % 5, k / 25);
            let vx = 1.0 + 0.9 * ((k * 37) % 11) as f64 / 10.0 + dvx;
            let vz = 0.5 * (((k * 53) % 7) as f64 - 3.0) / 3.0 + dvz;
            (0.003 + 0.006 * i as f64 + dx, 0.008 + 0.0055 * l as f64, 0.003 + 0.006 * j as f64 + dz, vx, vy, vz, w, -w, 0.5 * w)
        }).collect()
    }
}

/// Two identical runs of a stack flowing down a 25° rough base (dt 1e-5 s, so the particles
/// travel several cells and the re-sorts move them), interrupted 40 times by a forced
/// rebuild: `Lists::rebuild` in one (histories carried by slot), export + rebuild with the
/// exported histories in the other (carried by id). States and histories must stay
/// identical to the bit. Returns how many slots the forced re-sorts moved and how many
/// histories they carried.
fn carry_by_slot_against_by_id(parts: &[P9], big: bool) -> (usize, usize) {
    let text = base_scene(parts, big)
        .replace("dt: 1e-6", "dt: 1e-5")
        .replace(
            "Gravity(g: 0.0, theta_deg: 0.0)",
            "Gravity(g: 9.81, theta_deg: 25.0)",
        );
    let (mut a, mut b) = (sim(&text), sim(&text));
    let (mut moved, mut carried) = (0, 0);
    for _ in 0..40 {
        for _ in 0..50 {
            a.step(false);
            b.step(false);
        }
        let ids = a.state.id.clone();
        a.lists.rebuild(&mut a.state, &a.model);
        let h = b.lists.export_history(&b.state);
        b.lists.rebuild_with_history(&mut b.state, &b.model, &h);
        moved += ids.iter().zip(&a.state.id).filter(|(p, q)| p != q).count();
        assert!(a.state == b.state, "states differ after a forced rebuild");
        let (ha, hb) = (
            a.lists.export_history(&a.state),
            b.lists.export_history(&b.state),
        );
        carried += ha.len();
        assert_eq!(ha, hb);
    }
    (moved, carried)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, .. ProptestConfig::default() })]

    /// [`carry_by_slot_against_by_id`] on random stacks, with and without a 12 mm sphere.
    /// (In some cases the run's own rebuilds keep the order sorted, so that the forced
    /// re-sorts move nobody; the fixed stack below is one where they do.)
    #[test]
    fn a_rebuild_carries_every_history_by_slot_as_by_id(parts in stack(), big in any::<bool>()) {
        let (_, carried) = carry_by_slot_against_by_id(&parts, big);
        prop_assert!(carried > 0);
    }
}

/// [`carry_by_slot_against_by_id`] on a fixed stack whose forced re-sorts move particles, so
/// the comparison runs through real permutations.
#[test]
fn a_rebuild_carries_histories_through_real_permutations() {
    let mut seed = 12345u64;
    let mut next = |lo: f64, hi: f64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
    };
    let parts: Vec<P9> = (0..100)
        .map(|k| {
            let (i, j, l) = (k % 5, (k / 5) % 5, k / 25);
            let w = next(-100.0, 100.0);
            (
                0.003 + 0.006 * i as f64 + next(-0.0004, 0.0004),
                0.008 + 0.0055 * l as f64,
                0.003 + 0.006 * j as f64 + next(-0.0004, 0.0004),
                next(1.0, 2.0),
                next(-0.5, 0.5),
                next(-1.0, 1.0),
                w,
                -w,
                0.5 * w,
            )
        })
        .collect();
    for big in [false, true] {
        let (moved, carried) = carry_by_slot_against_by_id(&parts, big);
        eprintln!("big {big}: moved {moved}, carried {carried}");
        assert!(moved > 0 && carried > 0, "moved {moved}, carried {carried}");
    }
}
