//! Outputs: atomic files, CSV streams, the summary, progress, particle frames (VTK, LAMMPS
//! dump), the contact network and the id convention (tags). The checkpoint is the
//! simulation's own (`sim::checkpoint`, re-exported here under its public name).

pub mod atomic;
pub use crate::sim::checkpoint;
pub mod contacts;
pub mod csv;
pub mod frames;
pub mod progress;
pub mod provenance;
pub mod reader;
pub mod run_folder;
pub mod summary;
pub mod tags;
