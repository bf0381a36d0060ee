//! Outputs: atomic files, CSV streams, the summary, timing, progress, checkpoints,
//! particle frames (VTK, LAMMPS dump), the contact network and the id convention (tags).

pub mod atomic;
pub mod checkpoint;
pub mod contacts;
pub mod csv;
pub mod frames;
pub mod progress;
pub mod provenance;
pub mod reader;
pub mod run_folder;
pub mod summary;
pub mod tags;
pub mod timing;
