//! Outputs: atomic files, CSV streams, the summary, timing, progress, checkpoints,
//! particle frames (VTK, LAMMPS dump) and plots.

pub mod atomic;
pub mod checkpoint;
pub mod csv;
pub mod frames;
pub mod progress;
pub mod provenance;
pub mod reader;
pub mod run_folder;
pub mod summary;
pub mod timing;
