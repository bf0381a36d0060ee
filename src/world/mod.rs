//! The World: entities and their components, and how a scene builds them.

pub mod base;
pub mod build;
pub mod components;
pub mod insert;
pub mod packing;
pub mod sync;

pub use build::{BuildError, build_world};
