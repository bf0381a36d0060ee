//! The stable counting sort of the list rebuild (particles by cell, stashed histories by
//! owner), on the step's thread team.
//!
//! Thread t counts the keys of its contiguous share of the elements; the places are laid out
//! key by key and, within a key, share by share; then every thread moves its elements to
//! their places in order. Elements with equal keys therefore keep their order, and the result
//! is that of the serial sort for any thread count.

use crate::team;

/// Sort elements `0..n` by `key(i) < nk`, stably. `start` gets `nk + 1` entries, where
/// each key's run begins (the last is `n`); `place(i, k)` is called once per element with
/// its place `k` in the sorted order, from several threads at once when `parallel` (no two
/// calls get the same `k`). `counts` is workspace.
pub fn counting_sort(
    n: usize,
    nk: usize,
    parallel: bool,
    key: &(dyn Fn(usize) -> usize + Sync),
    start: &mut Vec<u32>,
    counts: &mut Vec<u32>,
    place: &(dyn Fn(usize, usize) + Sync),
) {
    let nt = if parallel { team::threads() } else { 1 };
    let run = |f: &(dyn Fn(usize, usize) + Sync)| team::run_if(nt > 1, f);
    counts.clear();
    counts.resize(nt * nk, 0);
    let cp = team::SharedMut::new(counts);
    run(&|tid, m| {
        // SAFETY: thread tid alone uses counts row tid.
        let c = unsafe { cp.slice(tid * nk, (tid + 1) * nk) };
        for i in team::share(tid, m, n) {
            c[key(i)] += 1;
        }
    });
    // places: key by key, and within a key share by share
    start.clear();
    start.resize(nk + 1, 0);
    let mut next = 0u32;
    for k in 0..nk {
        start[k] = next;
        for t in 0..nt {
            let c = &mut counts[t * nk + k];
            let here = *c;
            *c = next;
            next += here;
        }
    }
    start[nk] = next;
    let cp = team::SharedMut::new(counts);
    run(&|tid, m| {
        // SAFETY: counts row tid is thread tid's; the places it hands out are disjoint from
        // every other thread's (laid out above).
        let c = unsafe { cp.slice(tid * nk, (tid + 1) * nk) };
        for i in team::share(tid, m, n) {
            let k = &mut c[key(i)];
            place(i, *k as usize);
            *k += 1;
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// Against a stable sort, on 1, 2 and 3 threads, with keys that repeat and keys that
    /// never occur.
    #[test]
    fn the_order_is_a_stable_sort_for_any_thread_count() {
        let n = 20_000;
        let nk = 3000;
        let keys: Vec<usize> = (0..n).map(|i| (i * 7919 + i / 3) % nk / 2 * 2).collect();
        let mut want: Vec<usize> = (0..n).collect();
        want.sort_by_key(|&i| keys[i]);
        for threads in 1..=3 {
            let pool = crate::team::pool(threads);
            let got = Mutex::new(vec![usize::MAX; n]);
            let (mut start, mut counts) = (vec![], vec![]);
            pool.install(|| {
                counting_sort(
                    n,
                    nk,
                    true,
                    &|i| keys[i],
                    &mut start,
                    &mut counts,
                    &|i, k| got.lock().unwrap()[k] = i,
                )
            });
            assert_eq!(got.into_inner().unwrap(), want, "{threads} threads");
            assert_eq!(start.len(), nk + 1);
            for k in 0..nk {
                let run = &want[start[k] as usize..start[k + 1] as usize];
                assert!(run.iter().all(|&i| keys[i] == k), "key {k}");
            }
            assert_eq!(start[nk] as usize, n);
        }
    }
}
