//! VTK frames (`frames/*.vtu` with a `.pvd` index) and `dump.lammpstrj`, the LAMMPS text dump
//! of the particles, every `output.frames.every` steps (`output.frames` with `vtk`, `dump`).
//! The dump is appended; the frames themselves are written by [`crate::output::frames`].

use super::RunObserver;
use crate::app::run::{RunError, RunOptions, Runner, io};
use crate::output::csv::CsvStream;
use crate::scene::schema::Scene;
use crate::sim::schedule::{Cadence, Needs};
use crate::sim::Sim;

/// A VTK frame and/or a dump frame.
pub(super) struct Frames;

impl RunObserver for Frames {
    const STREAM: Option<&'static str> = Some("dump.lammpstrj");

    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        let f = r.scene.output.frames.as_ref()?;
        Some((Cadence::every(f.every), Needs::STATE))
    }

    /// `dump.lammpstrj`, when the scene asks for it.
    fn create(scene: &Scene, _sim: &Sim, opts: &RunOptions) -> Result<Option<CsvStream>, RunError> {
        let s = match &scene.output.frames {
            Some(f) if f.dump => Some(
                CsvStream::create_raw(&opts.out.join("dump.lammpstrj"))
                    .map_err(io("creating dump.lammpstrj"))?,
            ),
            _ => None,
        };
        Ok(s)
    }

    fn reopen(
        scene: &Scene,
        _sim: &Sim,
        opts: &RunOptions,
        len: u64,
    ) -> Result<Option<CsvStream>, RunError> {
        let s = match &scene.output.frames {
            Some(f) if f.dump => Some(
                CsvStream::resume(&opts.out.join("dump.lammpstrj"), len)
                    .map_err(io("reopening dump.lammpstrj"))?,
            ),
            _ => None,
        };
        Ok(s)
    }

    fn run(r: &mut Runner) -> Result<(), RunError> {
        let Some(fr) = r.scene.output.frames.clone() else {
            return Ok(());
        };
        let step = r.sim.state.step;
        r.sim.sync_world();
        if fr.vtk {
            r.obs.frame_steps.retain(|&k| k < step);
            r.obs.frame_steps.push(step);
            crate::output::frames::write_vtu(&r.opts.out, &r.sim, &r.obs.frame_steps)
                .map_err(io("writing a VTK frame"))?;
        }
        if let Some(d) = r.streams.get(super::Observer::Frames) {
            let mut buf = Vec::new();
            crate::output::frames::append_dump(&mut buf, &r.sim).map_err(io("writing the dump"))?;
            d.text(&String::from_utf8_lossy(&buf))
                .map_err(io("writing the dump"))?;
        }
        Ok(())
    }
}
