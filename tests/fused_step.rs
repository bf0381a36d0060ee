//! The fused end-of-step pass (`Sim::step_fused`) runs the same floating-point operations in
//! the same order as the unfused systems, so a run must not change by a single bit when steps
//! are fused. Checked on the quick chute (walls, glued base, an intruder on its tether, list
//! rebuilds, settling then tilting gravity) with both integrators.

mod common;
use common::*;

fn quick(integrator: &str) -> String {
    let text = std::fs::read_to_string("scenes/quick.ron").unwrap();
    assert!(text.contains("dt:") && text.contains("time:"));
    text.replacen("dt:", &format!("integrator: {integrator}, dt:"), 1)
        .replacen(
            "time:",
            "intruder: Intruder(diameter: 0.01, density: 2500.0, y0: 0.04), time:",
            1,
        )
}

fn compare(integrator: &str) {
    let text = quick(integrator);
    let mut a = sim(&text);
    let mut b = sim(&text);
    // across the end of settling (gravity changes direction) and several rebuilds
    let settle = a.model.settle_steps;
    let n = settle + 3000;
    let mut start = settle.saturating_sub(3000);
    for _ in 0..start {
        a.step(false);
        b.step(false);
    }
    let r0 = a.lists.rebuilds;
    for k in 0..(n - start) {
        a.step(false);
        // fused runs, broken by an unfused step now and then (observer steps)
        if k % 997 == 0 || k + 1 == n - start {
            b.step(false);
        } else {
            b.step_fused(false);
        }
    }
    start = n;
    assert!(
        a.lists.rebuilds >= r0 + 2,
        "only {} rebuilds",
        a.lists.rebuilds - r0
    );
    assert_eq!(a.state.step, start);
    assert_eq!(b.lists.rebuilds, a.lists.rebuilds);
    assert_same(&a, &b);
}

/// A bed with contacts, and every particle's x, v, ω, F, τ and the tether state agree to the
/// bit.
fn assert_same(a: &granlift::sim::Sim, b: &granlift::sim::Sim) {
    assert_same_particles(a, b);
    assert_eq!(a.spring_force.to_bits(), b.spring_force.to_bits());
    assert_eq!(a.tether_y.to_bits(), b.tether_y.to_bits());
}

#[test]
fn fused_steps_are_bit_identical_velocity_verlet() {
    compare("VelocityVerlet");
}

#[test]
fn fused_steps_are_bit_identical_synchronized() {
    compare("Synchronized");
}

/// The parallel list build, contact pass and end-of-step pass against one thread, on a bed
/// with contacts everywhere: blocks and pieces are fixed by the list, so every sum runs in
/// the same order and 1, 2 and 3 threads agree to the bit (3 threads share the 2 force
/// blocks unevenly: one thread has none). On 2 threads each thread has one block, and the
/// contact pass does the end of step too (`systems::contact_pass::fused_end`), its far particles while the
/// other block's contacts still run; with each rebuild test (MeanFlow sums the displacements
/// piece by piece).
#[test]
fn fused_steps_are_bit_identical_for_1_2_and_3_threads() {
    let text = std::fs::read_to_string("scenes/scaling/chute_16k.ron").unwrap();
    for rebuild in ["Advected", "MeanFlow", "Displacement"] {
        let text = text.replacen(
            "Neighbour(skin: 0.001)",
            &format!("Neighbour(skin: 0.001, rebuild: {rebuild})"),
            1,
        );
        assert!(text.contains(rebuild));
        // the bottom of the falling lattice reaches the base and packs: contacts,
        // cross-block shares and rebuilds
        let run = |threads| stepped(&text, threads, |_| 4000);
        let a = run(1);
        assert!(a.state.n() >= 2 * 4096);
        assert!(a.lists.rebuilds >= 2, "only {} rebuilds", a.lists.rebuilds);
        assert_eq!(a.lists.ss.n_blocks(), 2);
        for threads in [2, 3] {
            let b = run(threads);
            // the contact pass did the end of every fused step on 2 threads, none on 3
            let want = if threads == 2 { 4000 } else { 0 };
            assert_eq!(b.forces.fused_passes, want, "{rebuild}, {threads} threads");
            assert_eq!(b.lists.rebuilds, a.lists.rebuilds, "{rebuild}");
            assert_same(&a, &b);
        }
    }
}

/// The same with a tethered intruder (a large particle: its pieces of the end-of-step pass go
/// to the last thread) on the quick chute (four 512-particle blocks).
#[test]
fn an_intruder_run_is_bit_identical_for_1_2_and_3_threads() {
    let text = quick("VelocityVerlet");
    // into the packed bed (the intruder rests on it) and across the tilt
    let run = |threads| stepped(&text, threads, |s| s.model.settle_steps + 1000);
    let a = run(1);
    assert!(a.state.n() > a.state.n_small, "no large particle");
    assert!(a.lists.ss.n_blocks() >= 3);
    for threads in [2, 3] {
        assert_same(&a, &run(threads));
    }
}

/// The scene run on `threads` threads for `steps(sim)` fused steps and one unfused one.
fn stepped(
    text: &str,
    threads: usize,
    steps: fn(&granlift::sim::Sim) -> u64,
) -> granlift::sim::Sim {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut s = sim(text);
        for _ in 0..steps(&s) {
            s.step_fused(false);
        }
        s.step(false);
        s
    })
}

/// Above `systems::PAR_MIN_PARTICLES` (100,000) the opening kick–drift and gravity of an
/// unfused step run on the thread team too (the one parallel layer inside the step): per
/// particle, so 1 and 2 threads agree to the bit on a 128,000-particle bed (the falling
/// lattice of its first steps: what is compared is those two passes, contacts or not).
#[test]
fn a_large_bed_steps_bit_identically_on_1_and_2_threads() {
    let text = std::fs::read_to_string("scenes/scaling/chute_128k.ron").unwrap();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut s = sim(&text);
            assert!(s.state.n() > granlift::systems::PAR_MIN_PARTICLES);
            for _ in 0..30 {
                s.step(true);
            }
            s
        })
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.state.n(), b.state.n());
    let bits = |s: &granlift::sim::Sim| -> Vec<u64> {
        (0..s.state.n())
            .flat_map(|k| {
                let (kin, f, t) = (&s.state.kin[k], s.state.f[k], s.state.t[k]);
                [kin.x, kin.v, kin.w, f, t]
                    .into_iter()
                    .flat_map(|v| v.to_array().map(f64::to_bits))
            })
            .collect()
    };
    assert!(bits(&a) == bits(&b), "1 and 2 threads differ");
    // the particles moved (the passes ran)
    assert!(a.state.kin.iter().any(|k| k.v.y != 0.0));
}
