//! `thermo.csv`: one row every `output.thermo_every` steps (and the initial state): step,
//! time, kinetic energy (translational + rotational), mean u_x, number of contacts and the
//! largest overlap over the smaller diameter of its pair.

use super::streams::header_comments;
use super::{RunError, RunOptions, io};
use crate::output::csv::CsvStream;
use crate::scene::schema::Scene;
use crate::sim::Sim;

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

pub(super) fn thermo_row(sim: &Sim) -> Vec<String> {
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
pub(super) fn create(scene: &Scene, sim: &Sim, opts: &RunOptions) -> Result<CsvStream, RunError> {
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

/// Reopen `thermo.csv`, cut back to its checkpointed length.
pub(super) fn reopen(opts: &RunOptions, len: &dyn Fn(&str) -> u64) -> Result<CsvStream, RunError> {
    let s = CsvStream::resume(&opts.out.join("thermo.csv"), len("thermo.csv"))
        .map_err(io("reopening thermo.csv"))?;
    Ok(s)
}
