//! granlift: a pure-Rust discrete element method (DEM) simulator for dense granular flows.
//!
//! Data flow: a RON [`scene`] is parsed and validated, resolved into a [`scene::Model`],
//! built into a hecs [`World`](hecs::World) of entities ([`world`]), packed into dense
//! arrays ([`state`]) and stepped by the ordered systems of the simulation's schedule
//! ([`sim::schedule`]). Probes observe the state at their cadences; outputs are written
//! atomically ([`output`]). The contact models ([`contact`]) sit below the scene, which holds
//! their schemas; `docs/architecture.md` gives the layers (no module imports a higher one).

// Scene errors carry the source text for rendering; they are rare, so their size does not
// matter. `!(x > 0.0)` is used on purpose in validation: it also rejects NaN.
#![allow(
    clippy::result_large_err,
    clippy::neg_cmp_op_on_partial_ord,
    clippy::needless_range_loop
)]

pub mod app;
pub mod contact;
pub mod issue;
pub mod lift;
pub mod limits;
pub mod output;
pub mod probe;
pub mod scene;
pub mod sim;
pub mod state;
pub mod stats;
pub mod systems;
pub mod team;
pub mod world;

pub use sim::Sim;
