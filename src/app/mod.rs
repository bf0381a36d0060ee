//! The commands of the CLI, as library functions (`main.rs` only parses arguments).

pub mod bench;
pub mod check;
pub mod export;
pub mod plot;
pub mod probes;
pub mod run;
pub mod scene_diff;
pub mod speed_error;
pub mod sweep;
pub mod tile;
