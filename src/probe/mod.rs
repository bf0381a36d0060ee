//! Probes: observers that sample the state at their cadences — slab profiles, the
//! coarse-grained fields of Eq. (10)–(11) as profiles and as the intruder point probe.

pub mod block_series;
pub mod cg_profiles;
pub mod coarse_grain;
pub mod frame;
pub mod point;
pub mod readings;
pub mod slab;
