//! Carrying the small–small contact histories across a list rebuild by slot.
//!
//! A rebuild re-sorts the small particles (new slot k takes old slot `perm[k]`) and builds
//! new rows. Every non-zero tangential history ξ of the old list is a pair (a, b) in old
//! slots, ξ being the displacement of a relative to b; its new entry is partner inv(b) in
//! row inv(a), or partner inv(a) in row inv(b), where ξ flips sign (the half list may store
//! the pair the other way round after the re-sort). Between two rebuilds a particle moves a
//! fraction of a cell, so inv(a) lies near a's old place along the cell curve and the
//! lookups stay in the cache; the id-keyed stash ([`super::history_stash`]), which sorts the
//! histories by particle id, remains for the rebuilds that change the particles (insertion,
//! checkpoint restore) and for the glued, wall and large-sphere pairs.
//!
//! Each pair is in a list at most once (three cells per periodic direction, checked by the
//! scene validation, so the half stencil meets a pair once and one image at most lies within
//! reach), so every new entry is written at most once: the result is the same for any
//! thread count and the same as the stash's.

use super::pair_list::J_MASK;
use crate::team::{self, SharedMut};
use glam::DVec3;

/// The previous list's rows, swapped out of the list before it is rebuilt, and the inverse
/// permutation (workspace of the rebuild).
#[derive(Debug, Default, Clone)]
pub struct PrevRows {
    /// Row starts, old slots (`n_small + 1`).
    pub start: Vec<u32>,
    /// `j | code << 28`, old slots.
    pub nbr: Vec<u32>,
    /// ξ per old entry.
    pub hist: Vec<DVec3>,
    /// ξ_r per old entry (empty without a rolling history).
    pub rhist: Vec<DVec3>,
    /// New slot of each old slot.
    inv: Vec<u32>,
}

impl PrevRows {
    /// Whether these are the rows of `n` small particles with histories.
    pub fn holds(&self, n: usize) -> bool {
        self.start.len() == n + 1 && self.hist.len() == self.nbr.len()
    }
}

/// Place of partner `j` in row `i` of (`start`, `nbr`).
#[inline]
fn find(start: &[u32], nbr: &[u32], i: usize, j: u32) -> Option<usize> {
    let (a, b) = (start[i] as usize, start[i + 1] as usize);
    nbr[a..b]
        .iter()
        .position(|&e| e & J_MASK == j)
        .map(|k| a + k)
}

/// Put every non-zero ξ of `prev` onto the new rows (`start`, `nbr`, in new slots) into
/// `hist`, which holds zeros; `perm[k]` is the old slot of new slot k. On the step's team
/// when `parallel`. With a rolling history (`rhist` as long as `hist`, zeros; `prev.rhist`
/// the old one) ξ_r goes along, with its sign kept when the pair is stored the other way.
pub fn carry(
    prev: &mut PrevRows,
    perm: &[u32],
    start: &[u32],
    nbr: &[u32],
    hist: &mut [DVec3],
    rhist: &mut [DVec3],
    parallel: bool,
) {
    let n = perm.len();
    assert!(prev.holds(n) && start.len() == n + 1 && hist.len() == nbr.len());
    let roll = !rhist.is_empty();
    assert!(!roll || (rhist.len() == hist.len() && prev.rhist.len() == prev.hist.len()));
    prev.inv.resize(n, 0);
    let ip = SharedMut::new(&mut prev.inv);
    let invert = |tid: usize, m: usize| {
        for k in team::share(tid, m, n) {
            let o = perm[k] as usize;
            assert!(o < n);
            // SAFETY: perm is a permutation of [0, n) (`CellGrid::sort`), so each old slot
            // is written once, by the thread that holds its new slot.
            unsafe { ip.slice(o, o + 1)[0] = k as u32 };
        }
    };
    team::run_if(parallel, &invert);
    let (old, inv) = (&*prev, &prev.inv);
    let (hp, rp) = (SharedMut::new(hist), SharedMut::new(rhist));
    let place = |tid: usize, m: usize| {
        for a in team::share(tid, m, n) {
            for p in old.start[a] as usize..old.start[a + 1] as usize {
                let h = old.hist[p];
                let rh = if roll { old.rhist[p] } else { DVec3::ZERO };
                if h == DVec3::ZERO && rh == DVec3::ZERO {
                    continue;
                }
                let (na, nb) = (inv[a], inv[(old.nbr[p] & J_MASK) as usize]);
                let put = |q: usize, v: DVec3| {
                    // SAFETY: q < hist.len() = rhist.len() (an entry of the new rows); each
                    // pair is in the new list at most once (module doc), so q is written once.
                    unsafe {
                        hp.slice(q, q + 1)[0] = v;
                        if roll {
                            rp.slice(q, q + 1)[0] = rh;
                        }
                    }
                };
                if let Some(q) = find(start, nbr, na as usize, nb) {
                    put(q, h);
                } else if let Some(q) = find(start, nbr, nb as usize, na) {
                    put(q, -h);
                }
                // else: the pair left the list's reach, its history ends (as in the stash)
            }
        }
    };
    team::run_if(parallel, &place);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows as (start, nbr) from per-row partner lists.
    fn rows(r: &[&[u32]]) -> (Vec<u32>, Vec<u32>) {
        let mut start = vec![0];
        let mut nbr = vec![];
        for row in r {
            nbr.extend(row.iter().map(|&j| j | (4 << 28)));
            start.push(nbr.len() as u32);
        }
        (start, nbr)
    }

    /// A pair keeps its ξ where the new list holds it the same way round, gets −ξ where the
    /// re-sort turned it round, and a pair that left the list loses it; any thread count.
    #[test]
    fn a_history_follows_its_pair_through_the_permutation() {
        // old rows: 0–1 (ξ a), 0–2 (zero), 1–3 (ξ b), 2–3 (ξ c)
        let (start, nbr) = rows(&[&[1, 2], &[3], &[3], &[]]);
        let (a, b, c) = (
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(-4.0, 0.5, 0.0),
            DVec3::new(0.0, 0.0, 7.0),
        );
        // new slot k takes old slot perm[k]: old 0 → 2, 1 → 0, 2 → 3, 3 → 1
        let perm = [1u32, 3, 0, 2];
        // new rows: old (0,1) = new (2,0) stored in row 2, the same way round; old (1,3) =
        // new (0,1) stored in row 1, turned round; old (2,3) = new (3,1): gone from the new
        // list; old (0,2) = new (2,3) in row 3
        let (ns, nn) = rows(&[&[], &[0], &[0], &[2]]);
        for threads in [1, 2, 3] {
            // the rolling column goes along, its sign kept where the pair is turned round
            let (ra, rb, rc) = (a * 3.0 + DVec3::Z, b * 5.0, c * 7.0);
            let mut prev = PrevRows {
                start: start.clone(),
                nbr: nbr.clone(),
                hist: vec![a, DVec3::ZERO, b, c],
                rhist: vec![ra, DVec3::ZERO, rb, rc],
                inv: vec![],
            };
            let mut hist = vec![DVec3::ZERO; nn.len()];
            let mut rhist = vec![DVec3::ZERO; nn.len()];
            team::pool(threads)
                .install(|| carry(&mut prev, &perm, &ns, &nn, &mut hist, &mut rhist, true));
            assert_eq!(hist, vec![-b, a, DVec3::ZERO], "{threads} threads");
            assert_eq!(rhist, vec![rb, ra, DVec3::ZERO], "{threads} threads");
        }
    }
}
