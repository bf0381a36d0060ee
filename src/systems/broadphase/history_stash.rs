//! Carrying contact histories across a list rebuild without hashing.
//!
//! Before the rebuild every non-zero history is stashed under the mobile id of its owner, as
//! (partner key, ξ); a mobile–mobile history is stashed under both ids, with ξ negated for the
//! partner (ξ is the displacement of the owner relative to the partner). After the new lists
//! are built, each new pair looks its history up in the short row of its owner's id.
//! Partner keys: mobile and glued spheres use their particle ids, walls `WALL_KEY - k`.

use super::counting_sort::counting_sort;
use crate::team::SharedMut;
use glam::DVec3;

/// Stashed entries below which [`HistoryStash::finish`] runs on one thread.
const PARALLEL_ENTRIES: usize = 8192;

/// Partner key of wall `k`.
pub const WALL_KEY: u32 = u32::MAX;

/// Append a mobile–mobile history under both ids (ξ negated for the partner).
#[inline]
pub fn push_pair(raw: &mut Vec<(u32, u32, DVec3)>, a: u32, b: u32, xi: DVec3) {
    raw.push((a, b, xi));
    raw.push((b, a, -xi));
}

/// Histories by owner id.
#[derive(Debug, Default, Clone)]
pub struct HistoryStash {
    raw: Vec<(u32, u32, DVec3)>,
    start: Vec<u32>,
    partner: Vec<u32>,
    xi: Vec<DVec3>,
    /// Workspace of the counting sort.
    counts: Vec<u32>,
}

impl HistoryStash {
    /// Start collecting.
    pub fn clear(&mut self) {
        self.raw.clear();
    }

    /// Stash ξ of `owner` (a mobile id) relative to `partner`.
    #[inline]
    pub fn push(&mut self, owner: u32, partner: u32, xi: DVec3) {
        self.raw.push((owner, partner, xi));
    }

    /// Stash a mobile–mobile history under both ids.
    #[inline]
    pub fn push_pair(&mut self, a: u32, b: u32, xi: DVec3) {
        push_pair(&mut self.raw, a, b, xi);
    }

    /// Stash `v` of `owner` relative to `partner`, and when the partner is mobile under its
    /// id too: negated when `antisymmetric` (ξ, the owner's displacement relative to the
    /// partner), as it is otherwise (the rolling displacement, the same from both sides).
    #[inline]
    pub fn push_keyed(
        &mut self,
        owner: u32,
        partner: u32,
        v: DVec3,
        mobile: bool,
        antisymmetric: bool,
    ) {
        self.raw.push((owner, partner, v));
        if mobile {
            self.raw
                .push((partner, owner, if antisymmetric { -v } else { v }));
        }
    }

    /// Append entries collected elsewhere (with [`push_pair`]), in their order.
    pub fn extend(&mut self, entries: &[(u32, u32, DVec3)]) {
        self.raw.extend_from_slice(entries);
    }

    /// Index the stash by owner id (ids below `n_ids`). Entries keep their push order
    /// within an owner, so lookups are deterministic: a stable counting sort by owner, on
    /// the step's team when the stash is large ([`counting_sort`]).
    pub fn finish(&mut self, n_ids: usize) {
        let total = self.raw.len();
        self.partner.clear();
        self.partner.resize(total, 0);
        self.xi.clear();
        self.xi.resize(total, DVec3::ZERO);
        let raw = &self.raw;
        let (pp, xp) = (
            SharedMut::new(&mut self.partner),
            SharedMut::new(&mut self.xi),
        );
        counting_sort(
            total,
            n_ids,
            total >= PARALLEL_ENTRIES,
            &|i| raw[i].0 as usize,
            &mut self.start,
            &mut self.counts,
            // SAFETY: each place k is handed out once (see `counting_sort`).
            &|i, k| unsafe {
                pp.slice(k, k + 1)[0] = raw[i].1;
                xp.slice(k, k + 1)[0] = raw[i].2;
            },
        );
    }

    /// ξ of `owner` relative to `partner`, zero if none was stashed.
    #[inline]
    pub fn get(&self, owner: u32, partner: u32) -> DVec3 {
        let o = owner as usize;
        if o + 1 >= self.start.len() {
            return DVec3::ZERO;
        }
        let (a, b) = (self.start[o] as usize, self.start[o + 1] as usize);
        for k in a..b {
            if self.partner[k] == partner {
                return self.xi[k];
            }
        }
        DVec3::ZERO
    }

    /// Number of stashed entries.
    pub fn len(&self) -> usize {
        self.raw.len()
    }

    pub fn is_empty(&self) -> bool {
        self.raw.is_empty()
    }

    /// All stashed (owner, partner, ξ), in push order.
    pub fn entries(&self) -> &[(u32, u32, DVec3)] {
        &self.raw
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_are_found_from_both_sides_with_opposite_sign() {
        let mut s = HistoryStash::default();
        s.clear();
        s.push_pair(3, 7, DVec3::new(1.0, 2.0, 3.0));
        s.push(3, WALL_KEY, DVec3::X);
        s.finish(10);
        assert_eq!(s.get(3, 7), DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(s.get(7, 3), DVec3::new(-1.0, -2.0, -3.0));
        assert_eq!(s.get(3, WALL_KEY), DVec3::X);
        assert_eq!(s.get(7, WALL_KEY), DVec3::ZERO);
        assert_eq!(s.get(9, 1), DVec3::ZERO);
    }

    /// The parallel counting sort: the same index on 1, 2 and 3 threads as a plain stable
    /// sort by owner, for a stash large enough to run on the team (owners repeat, and one
    /// owner has the same partner twice: the first pushed is found).
    #[test]
    fn the_index_is_a_stable_sort_by_owner_for_any_thread_count() {
        let n_ids = 5000u32;
        let mut raw = vec![];
        let mut r = 12345u64;
        for k in 0..(3 * PARALLEL_ENTRIES as u32) {
            r = r
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let o = ((r >> 33) % n_ids as u64) as u32;
            raw.push((o, k, DVec3::new(k as f64, -(o as f64), 0.5)));
        }
        raw.push((7, 3, DVec3::X));
        raw.push((7, 3, DVec3::Y));
        let mut want = raw.clone();
        want.sort_by_key(|e| e.0);
        for threads in 1..=3 {
            let pool = crate::team::pool(threads);
            let s = pool.install(|| {
                let mut s = HistoryStash::default();
                s.extend(&raw);
                s.finish(n_ids as usize);
                s
            });
            let got: Vec<(u32, u32, DVec3)> = (0..n_ids as usize)
                .flat_map(|o| {
                    let s = &s;
                    (s.start[o] as usize..s.start[o + 1] as usize)
                        .map(move |k| (o as u32, s.partner[k], s.xi[k]))
                })
                .collect();
            assert_eq!(got, want, "{threads} threads");
            assert_eq!(s.get(7, 3), DVec3::X);
        }
    }
}
