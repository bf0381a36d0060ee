//! One core's memory bandwidth against the size of the data it streams: the roof the
//! end-of-step pass meets on large beds (README, *Performance*, "Where the large bed's time
//! goes").
//!
//! `cargo bench --bench memory_bandwidth [-- MB ...]`: for each size (default 8 to 1024 MB in
//! all) two loops over f64 arrays on one thread, best of several passes:
//! - *triad* `c = a + 1.5 b` (three arrays, each a third of the size): bytes read and written
//!   counted once each (the write-allocate read of `c` not counted);
//! - *update* `a = 0.999 a + b; c += 1` (read–modify–write of two arrays, one read-only), the
//!   access pattern of the end-of-step pass (records read, changed and written back; forces
//!   read): its bytes counted as read + written.
//!
//! Where the data fit the caches both run far faster than where they stream from DRAM; the
//! step of a scene whose arrays outgrow the last-level cache pays the DRAM rate.

use std::hint::black_box;
use std::time::Instant;

fn best_of(passes: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..passes {
        let t0 = Instant::now();
        f();
        best = best.min(t0.elapsed().as_secs_f64());
    }
    best
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![8, 32, 64, 128, 256, 512, 1024]
    } else {
        sizes
    };
    println!("size [MB] | triad [GB/s] | update [GB/s]   (one thread, best pass)");
    for mb in sizes {
        let n = (mb << 20) / 8 / 3;
        let mut a = vec![1.0f64; n];
        let b = vec![2.0f64; n];
        let mut c = vec![0.0f64; n];
        // about 4 GB streamed per size, at least 3 passes
        let passes = (4096 / mb).clamp(3, 400);
        let triad = best_of(passes, || {
            for ((c, a), b) in c.iter_mut().zip(&a).zip(&b) {
                *c = a + 1.5 * b;
            }
            black_box(&mut c);
        });
        let update = best_of(passes, || {
            for ((a, b), c) in a.iter_mut().zip(&b).zip(c.iter_mut()) {
                *a = 0.999 * *a + b;
                *c += 1.0;
            }
            black_box(&mut a);
            black_box(&mut c);
        });
        let bytes = (n * 8) as f64;
        println!(
            "{mb:>9} | {:>12.1} | {:>13.1}",
            3.0 * bytes / triad / 1e9,
            5.0 * bytes / update / 1e9
        );
    }
}
