//! The one particle id convention of every output: 1-based, as LAMMPS atom tags.
//!
//! Internally mobile particles have ids 0..n_ids (bed, explicit particles, intruder) and glued
//! spheres `GLUED_ID_BASE + k` ([`crate::world::build`]). Outside (the dumps, the VTK
//! frames' `id`, `export-lammps`, the contact output) a mobile particle of id i is tag i + 1
//! and the k-th glued sphere is tag n_ids + k + 1: tags 1..n_mobile then the glued spheres,
//! which is the numbering `export-lammps` writes and `import-lammps` reads back.

use crate::state::State;
use crate::world::build::GLUED_ID_BASE;

/// Maps internal ids to tags for one state.
#[derive(Debug, Clone, Copy)]
pub struct Tags {
    /// One past the largest mobile id (the mobile tags are 1..=n_ids).
    n_ids: u64,
}

impl Tags {
    pub fn of(st: &State) -> Tags {
        Tags {
            n_ids: st.slot_of_id.len() as u64,
        }
    }

    /// Tags for `n_ids` mobile ids (0..n_ids).
    pub fn with_mobile_ids(n_ids: u64) -> Tags {
        Tags { n_ids }
    }

    /// The tag of an internal id (mobile or glued).
    pub fn tag(&self, id: u32) -> u64 {
        if id >= GLUED_ID_BASE {
            self.n_ids + u64::from(id - GLUED_ID_BASE) + 1
        } else {
            u64::from(id) + 1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mobile ids 0..n become 1..=n; the glued spheres follow without a gap or overlap.
    #[test]
    fn tags_are_one_based_and_glued_follow_the_mobile() {
        let t = Tags::with_mobile_ids(3);
        assert_eq!((t.tag(0), t.tag(2)), (1, 3));
        assert_eq!(t.tag(GLUED_ID_BASE), 4);
        assert_eq!(t.tag(GLUED_ID_BASE + 5), 9);
    }
}
