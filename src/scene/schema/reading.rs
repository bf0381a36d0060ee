//! The reading of Eq. (10) at a focus particle, as a scene names it (`probes.point.reading`):
//! which contacts, which kinetic part and which volume make the pressure P1 at the intruder.
//! The parts it combines are measured by `probe::readings` (its module docs give the split);
//! `docs/delta-p.md` gives the argument for the default.

use serde::{Deserialize, Serialize};

/// Which contacts enter the contact stress.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Contacts {
    /// Every contact whose branch segment crosses the sphere (Eq. 10 as written).
    #[default]
    All,
    /// Only contacts that do not touch the focus.
    Bed,
    /// The bed contacts plus the partners' part (contact point to partner centre) of the
    /// focus's contacts: the bed material's own stress.
    BedSide,
}

/// Which particles enter the kinetic stress (and T).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Kinetic {
    /// Bed particles only (the paper's T is over bed particles).
    #[default]
    Bed,
    /// The bed particles and the focus.
    All,
}

/// The normalising volume.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Volume {
    /// The CG sphere, V_w.
    #[default]
    Sphere,
    /// The sphere minus the focus's part of it, V_w − V(F ∩ sphere).
    BedPart,
}

/// One reading of Eq. (10) at the intruder.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Reading {
    #[serde(default)]
    pub contacts: Contacts,
    #[serde(default)]
    pub kinetic: Kinetic,
    #[serde(default)]
    pub volume: Volume,
}

impl Reading {
    /// Eq. (10) as written: all contacts, bed kinetic part, V_w (the probe's `p_pa`).
    pub const EQ10: Reading = Reading {
        contacts: Contacts::All,
        kinetic: Kinetic::Bed,
        volume: Volume::Sphere,
    };

    /// The twelve readings, Eq. (10) as written first.
    pub fn all() -> Vec<Reading> {
        let mut v = vec![];
        for contacts in [Contacts::All, Contacts::Bed, Contacts::BedSide] {
            for volume in [Volume::Sphere, Volume::BedPart] {
                for kinetic in [Kinetic::Bed, Kinetic::All] {
                    v.push(Reading {
                        contacts,
                        kinetic,
                        volume,
                    });
                }
            }
        }
        v
    }

    /// A short label: `contacts/kinetic/volume`, e.g. `all/bed/sphere`.
    pub fn label(&self) -> String {
        let c = match self.contacts {
            Contacts::All => "all",
            Contacts::Bed => "bed",
            Contacts::BedSide => "bedside",
        };
        let k = match self.kinetic {
            Kinetic::Bed => "bed",
            Kinetic::All => "all",
        };
        let v = match self.volume {
            Volume::Sphere => "sphere",
            Volume::BedPart => "bedpart",
        };
        format!("{c}/{k}/{v}")
    }
}
