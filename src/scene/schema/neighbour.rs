//! The neighbour lists: the Verlet skin, the size of a force block and the rebuild
//! criterion (a particle's displacement since the last build, or its displacement relative
//! to the mean advection).

use serde::{Deserialize, Serialize};

/// Neighbour-list settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Neighbour {
    /// Verlet skin [m]; `None` means 0.4 bed diameters.
    #[serde(default)]
    pub skin: Option<f64>,
    /// When the list is rebuilt.
    #[serde(default)]
    pub rebuild: Rebuild,
    /// Particles per force block, on average: a bed of n particles has ⌈n / block⌉ blocks,
    /// whose boundaries are placed at every list build at equal estimated work (per
    /// particle: its list entries plus 8 × its contacts), so a dense bottom block holds
    /// fewer particles than a dilute top one. Results depend on the blocks (summation
    /// order) but not on the thread count. Blocks are the parallel tasks of the contact and
    /// end-of-step passes; a touching pair across two blocks goes through a buffer, so
    /// larger blocks mean fewer such pairs but fewer tasks. The default 8192 gives chute25
    /// (16,000 particles) two blocks, one per core; with more threads on a small scene,
    /// choose about n / threads.
    #[serde(default = "default_block")]
    pub block: usize,
}

impl Default for Neighbour {
    fn default() -> Self {
        Neighbour {
            skin: None,
            rebuild: Rebuild::default(),
            block: default_block(),
        }
    }
}

fn default_block() -> usize {
    8192
}

/// Rebuild criteria; all are exact (no contact can be missed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Rebuild {
    /// Rebuild when a particle has moved more than half the skin since the last build.
    Displacement,
    /// Rebuild when a particle has moved more than half the skin relative to the mean
    /// displacement of all mobile particles (pair distances are invariant under a common
    /// translation).
    MeanFlow,
    /// Rebuild when the displacements relative to the mean flow profile u_x(y) measured at
    /// the last build, plus the shear that profile implies across a neighbour distance, could
    /// have closed the skin: 2 max|x − x_ref − U(y_ref) t e_x| + G t (c + s) ≥ s, with G the
    /// profile's largest shear rate, c the largest contact distance, s the skin.
    #[default]
    Advected,
}
