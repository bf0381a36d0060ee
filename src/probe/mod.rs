//! Probes: observers that sample the state at their cadences.

pub mod slab;
