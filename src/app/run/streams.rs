//! The append-only output streams of a run and the comment header they share (version,
//! provenance, scene, seed, dt, θ, then one line per column). Their lengths go into every
//! checkpoint; a resume cuts each file back to its length there. One file per format
//! writes its header and rows: [`super::thermo`], [`super::tether`], [`super::dump`],
//! [`super::contacts`].

use crate::output::csv::CsvStream;
use crate::output::provenance::Provenance;
use crate::scene::schema::Scene;
use crate::sim::Sim;
use std::collections::BTreeMap;

pub(super) struct Streams {
    pub(super) thermo: CsvStream,
    pub(super) tether: Option<CsvStream>,
    pub(super) dump: Option<CsvStream>,
    /// `contacts.dump` (`output.contacts`).
    pub(super) contacts: Option<CsvStream>,
}

impl Streams {
    pub(super) fn lengths(&mut self) -> std::io::Result<BTreeMap<String, u64>> {
        let mut m = BTreeMap::new();
        m.insert("thermo.csv".into(), self.thermo.sync()?);
        if let Some(t) = self.tether.as_mut() {
            m.insert("tether.csv".into(), t.sync()?);
        }
        if let Some(t) = self.dump.as_mut() {
            m.insert("dump.lammpstrj".into(), t.sync()?);
        }
        if let Some(t) = self.contacts.as_mut() {
            m.insert("contacts.dump".into(), t.sync()?);
        }
        Ok(m)
    }
}

pub(super) fn header_comments(
    scene: &Scene,
    sim: &Sim,
    what: &str,
    columns: &[(&str, &str)],
) -> Vec<String> {
    let mut c = vec![
        format!("granlift {} {what}", env!("CARGO_PKG_VERSION")),
        Provenance::current().header_line(),
        format!(
            "scene {} seed {} dt {:e} s theta {} deg",
            scene.name, scene.seed, sim.model.dt, scene.gravity.theta_deg
        ),
    ];
    for (k, v) in columns {
        c.push(format!("{k}: {v}"));
    }
    c
}
