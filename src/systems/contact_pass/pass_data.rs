//! The plain data one contact pass hands its parts (the candidate scan, the batch assembly,
//! the glued-sphere and wall pass): the read-only inputs, the small–small list's arrays and
//! one block's outputs.

use super::work::Diag;
use crate::contact::params::PairParams;
use crate::scene::resolve::WallSpec;
use crate::state::KinView;
use crate::systems::broadphase::large::{ExtraPair, WallPair};
use crate::systems::broadphase::pair_list::CrossShare;
use glam::DVec3;

/// Read-only inputs of the pair loops.
pub(super) struct Ctx<'a> {
    /// x, v, ω of each particle.
    pub kin: KinView<'a>,
    /// Radius by species [m]: the pair loops read a particle's radius from its species
    /// (one byte per particle, 1 MB at a million particles) rather than from the 8 B per
    /// particle radius array, whose partner reads miss the cache once the scene outgrows it.
    pub sp_radius: &'a [f64],
    pub glued_x: &'a [DVec3],
    pub glued_radius: &'a [f64],
    pub pair_glued: &'a [PairParams],
    pub walls: &'a [WallSpec],
    /// Particle–wall parameters by the particle's species.
    pub wall_params: &'a [PairParams],
    pub species: &'a [u8],
    pub pair: &'a [PairParams],
    pub ns: usize,
    pub shifts: &'a [DVec3; 9],
    pub dt: f64,
    pub diag: bool,
    /// Prefetch the partners' data ahead of the scan ([`crate::systems::broadphase::Lists::prefetch_on`]).
    pub prefetch: bool,
}

impl Ctx<'_> {
    /// Radius of particle `a` [m], from its species.
    ///
    /// # Safety
    /// `a` must be a slot of the particles.
    #[inline(always)]
    pub unsafe fn radius_of(&self, a: usize) -> f64 {
        unsafe {
            *self
                .sp_radius
                .get_unchecked(*self.species.get_unchecked(a) as usize)
        }
    }
}

/// Read-only parts of the small–small list.
pub(super) struct SsRefs<'a> {
    pub start: &'a [u32],
    pub owner: &'a [u32],
    pub nin: &'a [u32],
    pub nbr: &'a [u32],
    pub block_start: &'a [u32],
}

/// The force and torque rows a pass adds to: slots `[i0, i0 + f.len())`.
pub(super) struct Rows<'a> {
    pub i0: usize,
    pub f: &'a mut [DVec3],
    pub t: &'a mut [DVec3],
}

/// Mutable outputs of one block.
pub(super) struct BlockOut<'a> {
    /// The block's particles' forces and torques.
    pub rows: Rows<'a>,
    /// First list entry of the block (its histories start there).
    pub p0: usize,
    pub hist: &'a mut [DVec3],
    /// ξ_r per entry (empty unless the rolling model keeps a history).
    pub rhist: &'a mut [DVec3],
    pub shares: &'a mut Vec<CrossShare>,
    /// The block's pairs with glued spheres (by particle) and their histories.
    pub glued: &'a [ExtraPair],
    pub glued_hist: &'a mut [DVec3],
    pub glued_rhist: &'a mut [DVec3],
    /// The block's wall pairs (by particle) and their histories.
    pub walls: &'a [WallPair],
    pub wall_hist: &'a mut [DVec3],
    pub wall_rhist: &'a mut [DVec3],
    pub diag: &'a mut Diag,
}
