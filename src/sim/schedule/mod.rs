//! The step, in order. This is the one place to read what a step does.
//!
//! ```text
//!   physics (physics.rs)
//!   integrate.kick_drift   v += F/m dt/2, ω += τ/I dt/2, x += v dt
//!   gravity                F = m g, τ = 0
//!   periodic.wrap          ┐ only when the rebuild test fires: wrap x, z into the box,
//!   broadphase.rebuild     ┘ reorder along the cell curve, rebuild the lists
//!   contact                pair forces and torques (sphere–sphere, glued, walls)
//!   tether                 F_y += −k_s (y − y0)             (only with an intruder)
//!   integrate.kick         cross-block force shares, then v += F/m dt/2, ω += τ/I dt/2
//!                          (inside the contact pass where each thread has one block:
//!                          `systems::contact_pass::fused_end`)
//!
//!   observers, each at its declared cadence, in this order (the registry
//!   `app::run::observers`, one line each; a test checks this table against it)
//!   watchdog               overlap and finiteness checks          state + diagnostics
//!   thermo                 thermo.csv row                          state + diagnostics
//!   tether row             tether.csv row                          step results
//!   spring mean            mean F_s,y over the averaging window    step results
//!   slab profile           profiles.csv sample                     state
//!   frames                 VTK / dump frame                        state
//!   contact frames         contacts.dump frame                     state + diagnostics
//!   probes                 CG profiles, point probe, w study       state + diagnostics
//!   intruder cell          φ_I of the intruders (phi_i.csv)        state
//!   settled                settled height, once                    state
//!   adaptive stop          lift SE against time.until_se           state
//!   checkpoint             on request (wall clock, signal)         state
//!   end                    final checkpoint and summary            state
//! ```
//!
//! The runner asks [`ObserverSchedule::plan`] before each step what its end does. When no
//! observer due there reads the state or the diagnostics, `integrate.kick` of the step and
//! `integrate.kick_drift`, `gravity` and the rebuild test of the next run as one pass over
//! the particles ([`crate::sim::Sim::step_fused`]): the same operations in the same order, so
//! the results are bit-identical to the unfused sequence. [`Phase`] records a fused step's
//! progress and is private to this module.
//!
//! The scene decides which systems exist: no intruder → no tether system and no tether
//! observers; the contact law is chosen once and monomorphised; probes exist only if
//! configured. Each observer is one file of `app::run::observers` (its cadence and needs,
//! the output stream it writes, what it records) plus its line in that folder's registry;
//! `observers.rs` here derives each step's plan from their declarations.

pub mod observers;
mod physics;

pub use observers::{Cadence, Declared, Needs, ObserverKey, ObserverSchedule, StepPlan};
pub use physics::{Phase, Schedule, System, prime, run_system, step};
