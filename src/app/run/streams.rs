//! The append-only output streams of a run and the comment header they share (version,
//! provenance, scene, seed, dt, θ, then one line per column). Their lengths go into every
//! checkpoint; a resume cuts each file back to its length there. Each stream belongs to the
//! observer that writes it, whose file (in [`super::observers`]) creates it with its header
//! and writes its rows.

use super::observers::Observer;
use crate::output::csv::CsvStream;
use crate::output::provenance::Provenance;
use crate::scene::schema::Scene;
use crate::sim::Sim;
use std::collections::BTreeMap;

/// The open streams, each under the observer that writes it.
#[derive(Default)]
pub(super) struct Streams {
    open: Vec<(Observer, &'static str, CsvStream)>,
}

impl Streams {
    /// Add `o`'s stream, if it has one in this run.
    pub(super) fn insert(&mut self, o: Observer, s: Option<CsvStream>) {
        if let Some(s) = s {
            let name = o
                .stream()
                .expect("an observer that opens a stream names it in RunObserver::STREAM");
            self.open.push((o, name, s));
        }
    }

    /// `o`'s stream, if it has one in this run.
    pub(super) fn get(&mut self, o: Observer) -> Option<&mut CsvStream> {
        self.open.iter_mut().find(|e| e.0 == o).map(|e| &mut e.2)
    }

    pub(super) fn has(&self, o: Observer) -> bool {
        self.open.iter().any(|e| e.0 == o)
    }

    /// Each stream's length after a flush, by file name (what a checkpoint records).
    pub(super) fn lengths(&mut self) -> std::io::Result<BTreeMap<String, u64>> {
        let mut m = BTreeMap::new();
        for (_, name, s) in &mut self.open {
            m.insert((*name).to_string(), s.sync()?);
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
