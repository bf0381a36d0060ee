//! Criterion benchmark of the whole step on a small flowing chute (the quick scene after
//! 0.1 s of flow). Particle-steps/s = 2,000 particles × 20 steps / time per iteration.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use granlift::sim::Sim;
use std::path::Path;

fn bench_step(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (scene, _, _) =
        granlift::scene::load(&root.join("scenes/sweeps/quick_base.ron")).expect("scene");
    let mut sim = Sim::new(scene).expect("builds");
    for _ in 0..40_000 {
        sim.step(false);
    }
    let n = sim.state.n() as u64;
    let mut g = c.benchmark_group("step");
    g.throughput(Throughput::Elements(20 * n));
    g.bench_function("quick_chute_20_steps", |b| {
        b.iter(|| {
            for _ in 0..20 {
                sim.step(false);
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
