//! The systems of the step, in the order the schedule ([`crate::schedule`]) runs them.

pub mod broadphase;
pub mod contact;
pub mod gravity;
pub mod integrate;
pub mod tether;
pub mod watchdog;
