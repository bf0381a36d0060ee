//! The outputs and their cadences: `thermo.csv`, `tether.csv`, the slab profiles, the
//! VTK/dump frames, the contact frames and the wall-clock checkpoint cadence.

use serde::{Deserialize, Serialize};

/// Outputs and their cadences.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// `thermo.csv` row every this many steps.
    #[serde(default = "default_thermo_every")]
    pub thermo_every: u64,
    /// `tether.csv` row every this many steps (intruder scenes).
    #[serde(default = "default_tether_every")]
    pub tether_every: u64,
    /// Time-averaged slab profiles along y.
    #[serde(default)]
    pub profiles: SlabProfiles,
    /// Checkpoint every this many wall-clock seconds (and always at the end).
    #[serde(default = "default_checkpoint_wall_s")]
    pub checkpoint_wall_s: f64,
    /// Particle frames for ParaView / OVITO.
    #[serde(default)]
    pub frames: Option<Frames>,
    /// The contact network as a LAMMPS `dump local` (`contacts.dump`); not written into
    /// `scene.ron` when absent, so that scenes without it keep their hash.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contacts: Option<Contacts>,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            thermo_every: default_thermo_every(),
            tether_every: default_tether_every(),
            profiles: SlabProfiles::default(),
            checkpoint_wall_s: default_checkpoint_wall_s(),
            frames: None,
            contacts: None,
        }
    }
}

fn default_thermo_every() -> u64 {
    1000
}
fn default_tether_every() -> u64 {
    10
}
fn default_checkpoint_wall_s() -> f64 {
    300.0
}

/// Slab profiles: solid fraction, mean u_x and the weight of material above, averaged in
/// time from `start`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlabProfiles {
    /// Slab width [m]; `None` means half a bed diameter.
    #[serde(default)]
    pub bin: Option<f64>,
    /// Sample every this many steps.
    #[serde(default = "default_profile_every")]
    pub every: u64,
    /// Start of the averaging window [s]; `None` means the second half of the run.
    #[serde(default)]
    pub start: Option<f64>,
}

impl Default for SlabProfiles {
    fn default() -> Self {
        SlabProfiles {
            bin: None,
            every: default_profile_every(),
            start: None,
        }
    }
}

fn default_profile_every() -> u64 {
    100
}

/// Particle frames.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frames {
    /// A frame every this many steps.
    pub every: u64,
    /// Write VTK PolyData (`frames/frame_*.vtp` and `frames.pvd`) for ParaView.
    #[serde(default = "yes")]
    pub vtk: bool,
    /// Write a LAMMPS-style text dump (`dump.lammpstrj`) for OVITO.
    #[serde(default = "yes")]
    pub dump: bool,
}

/// The contact network output (see [`crate::output::contacts`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contacts {
    /// Every this many steps.
    pub every: u64,
}

fn yes() -> bool {
    true
}
