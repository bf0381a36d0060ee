//! Carrying contact histories across a list rebuild without hashing.
//!
//! Before the rebuild every non-zero history is stashed under the mobile id of its owner, as
//! (partner key, ξ); a mobile–mobile history is stashed under both ids, with ξ negated for the
//! partner (ξ is the displacement of the owner relative to the partner). After the new lists
//! are built, each new pair looks its history up in the short row of its owner's id.
//! Partner keys: mobile and glued spheres use their particle ids, walls `WALL_KEY - k`.

use glam::DVec3;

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

    /// Append entries collected elsewhere (with [`push_pair`]), in their order.
    pub fn extend(&mut self, entries: &[(u32, u32, DVec3)]) {
        self.raw.extend_from_slice(entries);
    }

    /// Index the stash by owner id (ids below `n_ids`). Entries keep their push order
    /// within an owner, so lookups are deterministic.
    pub fn finish(&mut self, n_ids: usize) {
        self.start.clear();
        self.start.resize(n_ids + 1, 0);
        for &(o, _, _) in &self.raw {
            self.start[o as usize + 1] += 1;
        }
        for k in 0..n_ids {
            self.start[k + 1] += self.start[k];
        }
        let total = self.raw.len();
        self.partner.clear();
        self.partner.resize(total, 0);
        self.xi.clear();
        self.xi.resize(total, DVec3::ZERO);
        let mut fill: Vec<u32> = self.start[..n_ids].to_vec();
        for &(o, p, x) in &self.raw {
            let k = fill[o as usize] as usize;
            fill[o as usize] += 1;
            self.partner[k] = p;
            self.xi[k] = x;
        }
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
}
