//! The commands of the CLI, as library functions: the grammar ([`cli`]), carrying a command
//! out ([`commands`]), and one module per command's work (`main.rs` only parses and exits).

pub mod adaptive_stop;
pub mod bench;
pub mod check;
pub mod cli;
pub mod commands;
pub mod core_round_trip;
pub mod export;
pub mod failure;
pub mod import_lammps;
pub mod interrupt;
pub mod lammps_data;
pub mod median;
pub mod plot;
pub mod probes;
pub mod run;
pub mod scene_diff;
pub mod slurm;
pub mod slurm_args;
pub mod speed_error;
pub mod steady;
pub mod sweep;
pub mod sweep_plan;
pub mod sweep_task;
pub mod tile;
