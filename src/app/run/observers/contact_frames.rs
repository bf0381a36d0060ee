//! `contacts.dump`: the contact records of the force evaluation every `output.contacts.every`
//! steps (a LAMMPS local dump; its columns are described in `contacts_columns.txt`). The
//! evaluation of a step whose frame is written must be diagnostic.

use super::RunObserver;
use crate::app::run::{RunError, RunOptions, Runner, io};
use crate::output::atomic::write_atomic;
use crate::output::csv::CsvStream;
use crate::scene::schema::Scene;
use crate::sim::schedule::{Cadence, Needs};
use crate::sim::Sim;

/// A contact frame (`contacts.dump`).
pub(super) struct ContactFrames;

impl RunObserver for ContactFrames {
    const STREAM: Option<&'static str> = Some("contacts.dump");

    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        let c = r.scene.output.contacts.as_ref()?;
        Some((Cadence::every(c.every), Needs::STATE_AND_CONTACTS))
    }

    fn create(scene: &Scene, sim: &Sim, opts: &RunOptions) -> Result<Option<CsvStream>, RunError> {
        create(scene, sim, opts)
    }

    fn reopen(
        scene: &Scene,
        _sim: &Sim,
        opts: &RunOptions,
        len: u64,
    ) -> Result<Option<CsvStream>, RunError> {
        reopen(scene, opts, len)
    }

    fn run(r: &mut Runner) -> Result<(), RunError> {
        match r.streams.get(super::Observer::ContactFrames) {
            Some(c) => c
                .text(&crate::output::contacts::frame(&r.sim))
                .map_err(io("writing contacts.dump")),
            None => Ok(()),
        }
    }
}

/// Create `contacts.dump` and write `contacts_columns.txt` when the scene asks for them.
fn create(scene: &Scene, sim: &Sim, opts: &RunOptions) -> Result<Option<CsvStream>, RunError> {
    let s = match &scene.output.contacts {
        Some(c) => {
            write_atomic(
                &opts.out.join("contacts_columns.txt"),
                crate::output::contacts::columns_text(sim, c.every).as_bytes(),
            )
            .map_err(io("writing contacts_columns.txt"))?;
            Some(
                CsvStream::create_raw(&opts.out.join("contacts.dump"))
                    .map_err(io("creating contacts.dump"))?,
            )
        }
        None => None,
    };
    Ok(s)
}

/// Reopen `contacts.dump`, cut back to its checkpointed length.
fn reopen(scene: &Scene, opts: &RunOptions, len: u64) -> Result<Option<CsvStream>, RunError> {
    let s = match &scene.output.contacts {
        Some(_) => Some(
            CsvStream::resume(&opts.out.join("contacts.dump"), len)
                .map_err(io("reopening contacts.dump"))?,
        ),
        None => None,
    };
    Ok(s)
}
