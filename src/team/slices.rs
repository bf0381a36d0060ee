//! Per-element maps over a slice and order-free reductions over `0..n`, each thread on its
//! share: results that do not depend on the split (per-element maps, minima, maxima,
//! counts), so any thread count gives the same bits.

use super::{SharedMut, run_if, share};
use std::ops::Range;

/// `f(k, &mut v[k])` for every k: on the team when `parallel`, each thread over its share
/// of the slice. For per-element maps, whose result does not depend on the split.
pub fn for_each_mut<T: Send, F: Fn(usize, &mut T) + Sync>(parallel: bool, v: &mut [T], f: F) {
    let n = v.len();
    let p = SharedMut::new(v);
    run_if(parallel, &|tid, m| {
        let r = share(tid, m, n);
        // SAFETY: the threads' shares are disjoint ranges of v, which outlives the pass.
        let part = unsafe { p.slice(r.start, r.end) };
        for (k, x) in r.zip(part) {
            f(k, x);
        }
    });
}

/// `part` over each thread's share of `0..n` (on the team when `parallel`), the parts'
/// results combined with `merge` in the order they finish: only for reductions whose result
/// does not depend on that order or on the split (minima, maxima, counts).
pub fn reduce<T: Send, P: Fn(Range<usize>) -> T + Sync, M: Fn(T, T) -> T + Sync>(
    parallel: bool,
    n: usize,
    init: T,
    part: P,
    merge: M,
) -> T {
    let acc = std::sync::Mutex::new(Some(init));
    run_if(parallel, &|tid, m| {
        let r = part(share(tid, m, n));
        let mut a = acc.lock().unwrap_or_else(|e| e.into_inner());
        *a = a.take().map(|a| merge(a, r));
    });
    acc.into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .expect("every part merged")
}

#[cfg(test)]
mod tests {
    use crate::team::*;

    /// Every element is visited once, with its own index, on any team size (odd lengths
    /// too, whose shares differ by one).
    #[test]
    fn for_each_mut_visits_every_element_once_with_its_index() {
        for n in [1, 2, 3] {
            pool(n).install(|| {
                for len in [0, 1, 7, 10_001] {
                    let mut v = vec![0usize; len];
                    for_each_mut(true, &mut v, |k, x| *x += k + 1);
                    assert!(
                        v.iter().enumerate().all(|(k, &x)| x == k + 1),
                        "{n} threads, {len}"
                    );
                }
            });
        }
    }

    /// A maximum and a count over the team equal the serial ones, on any team size.
    #[test]
    fn reduce_gives_the_serial_maximum_and_count() {
        let v: Vec<f64> = (0..10_007).map(|k| ((k * 7919) % 10_007) as f64).collect();
        for n in [1, 2, 3] {
            pool(n).install(|| {
                let max = reduce(
                    true,
                    v.len(),
                    f64::NEG_INFINITY,
                    |r| v[r].iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    f64::max,
                );
                assert_eq!(max, 10_006.0);
                let count = reduce(true, v.len(), 0usize, |r| r.len(), |a, b| a + b);
                assert_eq!(count, v.len());
            });
        }
    }
}
