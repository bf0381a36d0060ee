//! `dump.lammpstrj`: the LAMMPS text dump of the particles at every frame
//! (`output.frames` with `dump`), appended; the frame itself is written by
//! [`crate::output::frames::append_dump`].

use super::{RunError, RunOptions, io};
use crate::output::csv::CsvStream;
use crate::scene::schema::Scene;

/// Create `dump.lammpstrj` when the scene asks for it.
pub(super) fn create(scene: &Scene, opts: &RunOptions) -> Result<Option<CsvStream>, RunError> {
    let s = match &scene.output.frames {
        Some(f) if f.dump => Some(
            CsvStream::create_raw(&opts.out.join("dump.lammpstrj"))
                .map_err(io("creating dump.lammpstrj"))?,
        ),
        _ => None,
    };
    Ok(s)
}

/// Reopen `dump.lammpstrj`, cut back to its checkpointed length.
pub(super) fn reopen(
    scene: &Scene,
    opts: &RunOptions,
    len: &dyn Fn(&str) -> u64,
) -> Result<Option<CsvStream>, RunError> {
    let s = match &scene.output.frames {
        Some(f) if f.dump => Some(
            CsvStream::resume(&opts.out.join("dump.lammpstrj"), len("dump.lammpstrj"))
                .map_err(io("reopening dump.lammpstrj"))?,
        ),
        _ => None,
    };
    Ok(s)
}
