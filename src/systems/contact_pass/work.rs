//! The contact pass's workspace and diagnostics: what a pass leaves behind for the watchdog,
//! the thermo output and the coarse-graining probes (contact count, largest overlap, one
//! record per contact, the reactions on glued spheres and walls).

use crate::team::Padded;
use glam::DVec3;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Counts its block as done when dropped (also on unwinding).
pub(super) struct Arrive<'a>(pub(super) &'a AtomicUsize);
impl Drop for Arrive<'_> {
    fn drop(&mut self) {
        self.0.fetch_add(1, Ordering::Release);
    }
}

/// What a recorded contact's partner is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartnerKind {
    Mobile,
    Glued,
    Wall,
}

/// One contact, for coarse graining: the force on `a` and the branch vector r = x_a − x_b
/// (for a wall: from the contact point to the centre of `a`). The branch segment runs from
/// x_a to x_a − r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactRecord {
    pub a: u32,
    pub b: u32,
    pub kind: PartnerKind,
    pub f: DVec3,
    pub r: DVec3,
}

/// Diagnostics of one block (or of the serial pass), alone on its cache lines: the blocks'
/// `Diag`s lie side by side and are written by different threads.
#[derive(Debug, Clone, Default)]
#[repr(align(128))]
pub struct Diag {
    pub contacts: u64,
    /// Largest δ / min(d_a, d_b).
    pub max_overlap_d: f64,
    /// The pair of the largest overlap: (slot a, partner, kind).
    pub worst: Option<(u32, u32, PartnerKind)>,
    pub records: Vec<ContactRecord>,
    /// Force of the block's particles on the glued spheres, every evaluation (not only
    /// diagnostic ones) [N].
    pub glued_reaction: DVec3,
    /// Force of the block's particles on each wall, every evaluation [N].
    pub wall_reaction: Vec<DVec3>,
}

impl Diag {
    pub(super) fn reset(&mut self) {
        self.contacts = 0;
        self.max_overlap_d = 0.0;
        self.worst = None;
        self.records.clear();
    }
    #[inline]
    pub(super) fn note(&mut self, a: u32, b: u32, kind: PartnerKind, ov: f64, f: DVec3, r: DVec3) {
        self.contacts += 1;
        if ov > self.max_overlap_d {
            self.max_overlap_d = ov;
            self.worst = Some((a, b, kind));
        }
        self.records.push(ContactRecord { a, b, kind, f, r });
    }
}

/// Buffers of the contact system (workspace).
#[derive(Debug, Default)]
pub struct ForceWork {
    /// One per block, plus one for the serial pass (last).
    pub diags: Vec<Diag>,
    /// Per block of the last pass with the end of step ([`crate::systems::contact_pass::fused_end`]):
    /// seconds of its contacts, and of its wait for the other blocks' contacts.
    pub fused_split: Vec<Padded<(f64, f64)>>,
    /// Blocks whose contacts are done, in a pass with the end of step.
    pub(super) blocks_done: AtomicUsize,
    /// Passes that did the end of step too, so far.
    pub fused_passes: u64,
    /// Force exerted by the particles on the glued spheres, last evaluation [N].
    pub glued_reaction: DVec3,
    /// Force exerted by the particles on each wall, last evaluation [N].
    pub wall_reaction: Vec<DVec3>,
    /// Whether the last evaluation filled the diagnostics.
    pub diag_valid: bool,
}

impl ForceWork {
    /// Contacts of the last diagnostic evaluation.
    pub fn contacts(&self) -> u64 {
        self.diags.iter().map(|d| d.contacts).sum()
    }
    /// Largest overlap over the smaller diameter, and where.
    pub fn max_overlap(&self) -> (f64, Option<(u32, u32, PartnerKind)>) {
        let mut best = (0.0, None);
        for d in &self.diags {
            if d.max_overlap_d > best.0 {
                best = (d.max_overlap_d, d.worst);
            }
        }
        best
    }
    /// All contact records of the last diagnostic evaluation, in a fixed order.
    pub fn records(&self) -> impl Iterator<Item = &ContactRecord> {
        self.diags.iter().flat_map(|d| d.records.iter())
    }
}
