//! `thermo.csv`: one row every `output.thermo_every` steps (and the initial state): step,
//! time, kinetic energy (translational + rotational), mean u_x, number of contacts and the
//! largest overlap over the smaller diameter of its pair.

use super::RunObserver;
use crate::app::run::streams::header_comments;
use crate::app::run::{RunError, RunOptions, Runner, io};
use crate::output::csv::CsvStream;
use crate::scene::schema::Scene;
use crate::sim::schedule::{Cadence, Needs};
use crate::sim::Sim;

/// The `thermo.csv` row: every `output.thermo_every` steps.
pub(super) struct Thermo;

impl RunObserver for Thermo {
    const STREAM: Option<&'static str> = Some("thermo.csv");

    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        Some((
            Cadence::every(r.scene.output.thermo_every),
            Needs::STATE_AND_CONTACTS,
        ))
    }

    /// `thermo.csv` with its header and the initial state (step 0) as its first row.
    fn create(scene: &Scene, sim: &Sim, opts: &RunOptions) -> Result<Option<CsvStream>, RunError> {
        let mut s = create(scene, sim, opts)?;
        s.row(&thermo_row(sim)).map_err(io("writing thermo.csv"))?;
        Ok(Some(s))
    }

    fn reopen(
        _scene: &Scene,
        _sim: &Sim,
        opts: &RunOptions,
        len: u64,
    ) -> Result<Option<CsvStream>, RunError> {
        let s = CsvStream::resume(&opts.out.join("thermo.csv"), len)
            .map_err(io("reopening thermo.csv"))?;
        Ok(Some(s))
    }

    fn run(r: &mut Runner) -> Result<(), RunError> {
        let row = thermo_row(&r.sim);
        match r.streams.get(super::Observer::Thermo) {
            Some(t) => t.row(&row).map_err(io("writing thermo.csv")),
            None => Ok(()),
        }
    }
}

fn thermo_columns() -> [&'static str; 6] {
    [
        "step",
        "t_s",
        "kinetic_energy_j",
        "mean_ux_m_s",
        "contacts",
        "max_overlap_over_d",
    ]
}

fn thermo_row(sim: &Sim) -> Vec<String> {
    let st = &sim.state;
    let ke = st.kinetic_energy(&sim.model);
    let ux = st.kin.iter().map(|k| k.v.x).sum::<f64>() / st.n().max(1) as f64;
    let (ov, _) = sim.forces.max_overlap();
    vec![
        st.step.to_string(),
        format!("{:.10e}", sim.time()),
        format!("{ke:e}"),
        format!("{ux:e}"),
        sim.forces.contacts().to_string(),
        format!("{ov:e}"),
    ]
}

/// Create `thermo.csv` with its header.
fn create(scene: &Scene, sim: &Sim, opts: &RunOptions) -> Result<CsvStream, RunError> {
    let cols = thermo_columns();
    let s = CsvStream::create(
        &opts.out.join("thermo.csv"),
        &header_comments(
            scene,
            sim,
            "thermo",
            &[
                (
                    "kinetic_energy_j",
                    "translational + rotational kinetic energy of the mobile particles [J]",
                ),
                (
                    "mean_ux_m_s",
                    "mean x velocity of the mobile particles [m/s]",
                ),
                ("contacts", "number of contacts (all kinds)"),
                (
                    "max_overlap_over_d",
                    "largest overlap over the smaller diameter of its pair",
                ),
            ],
        ),
        &cols,
    )
    .map_err(io("creating thermo.csv"))?;
    Ok(s)
}
