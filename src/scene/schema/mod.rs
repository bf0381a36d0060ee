//! The RON scene schema: what a user writes in `scenes/*.ron`.
//!
//! Every quantity is in SI units (m, kg, s, N). Fields that carry a dimensionless multiple of
//! a diameter end in `_d`. Structs reject unknown fields, so a typo is an error with the list
//! of allowed names. Defaults are filled in by serde and written out in full to the run's
//! `scene.ron`, so the file in a run folder is always the complete scene as run.
//!
//! The sections of a scene, one file each, all re-exported here:
//! `domain.rs` (box and gravity), `species.rs`, `contact.rs`, `bed.rs`, `bodies.rs` (particles,
//! glued particles, rough base, walls), `intruder.rs`, `time.rs`, `neighbour.rs`, `output.rs`,
//! `probes.rs`, `watchdog.rs`.

mod bed;
mod bodies;
mod contact;
mod domain;
mod intruder;
mod neighbour;
mod output;
mod probes;
pub mod reading;
mod species;
mod time;
mod watchdog;

pub use bed::*;
pub use bodies::*;
pub use contact::*;
pub use domain::*;
pub use intruder::*;
pub use neighbour::*;
pub use output::*;
pub use probes::*;
use serde::{Deserialize, Serialize};
pub use species::*;
pub use time::*;
pub use watchdog::*;

/// A complete simulation scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A short name, used in output headers.
    pub name: String,
    /// Seed of every random choice made while building the scene (packing jitter, base
    /// positions, initial velocities). Same seed → bit-identical run.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// The periodic box.
    pub domain: Domain,
    /// Gravity in the chute frame.
    pub gravity: Gravity,
    /// The particle species (size and material density) used by bed, base and particles.
    pub species: Vec<Species>,
    /// The contact law for every pair (sphere–sphere and sphere–wall).
    pub contact: Contact,
    /// The bed: many mobile particles from a generated loose packing.
    #[serde(default)]
    pub bed: Option<Bed>,
    /// Mobile particles placed one by one (small test scenes).
    #[serde(default)]
    pub particles: Vec<Particle>,
    /// Glued (frozen) spheres placed one by one: they never move, they take part in contacts.
    #[serde(default)]
    pub glued: Vec<Glued>,
    /// The rough base: glued spheres placed at random on the bottom plate.
    #[serde(default)]
    pub base: Option<RoughBase>,
    /// Flat horizontal walls (planes y = const).
    #[serde(default)]
    pub walls: Vec<Wall>,
    /// The spring-tethered intruder of the lift experiment.
    #[serde(default)]
    pub intruder: Option<Intruder>,
    /// Time step, duration and integrator.
    pub time: Time,
    /// Neighbour-list settings.
    #[serde(default)]
    pub neighbour: Neighbour,
    /// What to write and how often.
    #[serde(default)]
    pub output: Output,
    /// Coarse-graining probes (profiles, intruder point probe).
    #[serde(default)]
    pub probes: Probes,
    /// Numerical safety limits (watchdog).
    #[serde(default)]
    pub watchdog: Watchdog,
}

fn default_seed() -> u64 {
    1
}
