//! Criterion benchmark of the batched contact kernel alone (Table 1 law, synthetic contacts),
//! with the widest SIMD the CPU has.

use criterion::{Criterion, criterion_group, criterion_main};

fn bench_kernel(c: &mut Criterion) {
    c.bench_function("contact_kernel_ns_per_contact", |b| {
        b.iter_custom(|iters| {
            let per_contact =
                granlift::systems::contact_pass::forces::time_kernel_batched(8192, iters as usize);
            std::time::Duration::from_secs_f64(per_contact * iters as f64)
        })
    });
}

criterion_group!(benches, bench_kernel);
criterion_main!(benches);
