//! `contacts.dump`: the contact records of the force evaluation every `output.contacts.every`
//! steps (a LAMMPS local dump; its columns are described in `contacts_columns.txt`). The
//! evaluation of a step whose frame is written must be diagnostic.

use super::{RunError, RunOptions, io};
use crate::output::atomic::write_atomic;
use crate::output::csv::CsvStream;
use crate::scene::schema::Scene;
use crate::sim::Sim;

/// Create `contacts.dump` and write `contacts_columns.txt` when the scene asks for them.
pub(super) fn create(
    scene: &Scene,
    sim: &Sim,
    opts: &RunOptions,
) -> Result<Option<CsvStream>, RunError> {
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
pub(super) fn reopen(
    scene: &Scene,
    opts: &RunOptions,
    len: &dyn Fn(&str) -> u64,
) -> Result<Option<CsvStream>, RunError> {
    let s = match &scene.output.contacts {
        Some(_) => Some(
            CsvStream::resume(&opts.out.join("contacts.dump"), len("contacts.dump"))
                .map_err(io("reopening contacts.dump"))?,
        ),
        None => None,
    };
    Ok(s)
}
