//! `tether.csv`: the tethered intruder's series, one row every `output.tether_every` steps.
//! A single intruder: t, y and the spring force F_s,y = −k_s (y − y0) at the height it was
//! computed at. A lattice of N intruders: the per-sample means over the N under the single
//! intruder's names (what the lift evaluation and the adaptive stop read), the smallest
//! surface gap (periodic minimum image), then every intruder's height and spring force.
//! With a lane spring (`intruder.k_z`), each intruder's lane offset z − z0 (minimum image)
//! and lane force F_z = −k_z (z − z0) follow; without one the file is as before.

use super::RunObserver;
use crate::app::run::streams::header_comments;
use crate::app::run::{RunError, RunOptions, Runner, io};
use crate::output::csv::CsvStream;
use crate::scene::schema::Scene;
use crate::sim::schedule::{Cadence, Needs};
use crate::sim::Sim;

/// The `tether.csv` row: every `output.tether_every` steps, with an intruder.
pub(super) struct TetherRow;

impl RunObserver for TetherRow {
    const STREAM: Option<&'static str> = Some("tether.csv");

    fn declare(r: &Runner) -> Option<(Cadence, Needs)> {
        (r.streams.has(super::Observer::TetherRow) && r.sim.intruder_slot().is_some()).then(|| {
            (
                Cadence::every(r.scene.output.tether_every),
                Needs::STEP_RESULTS,
            )
        })
    }

    fn create(scene: &Scene, sim: &Sim, opts: &RunOptions) -> Result<Option<CsvStream>, RunError> {
        create(scene, sim, opts)
    }

    fn reopen(
        _scene: &Scene,
        sim: &Sim,
        opts: &RunOptions,
        len: u64,
    ) -> Result<Option<CsvStream>, RunError> {
        reopen(sim, opts, len)
    }

    fn run(r: &mut Runner) -> Result<(), RunError> {
        let mut row = if r.sim.tethers.len() == 1 {
            // the height the spring force was computed at (x may already be drifted)
            vec![
                format!("{:.10e}", r.sim.time()),
                format!("{:e}", r.sim.tether_y),
                format!("{:e}", r.sim.spring_force),
            ]
        } else {
            lattice_tether_row(&r.sim)
        };
        row.extend(lane_values(&r.sim));
        match r.streams.get(super::Observer::TetherRow) {
            Some(t) => t.row(&row).map_err(io("writing tether.csv")),
            None => Ok(()),
        }
    }
}

/// Create `tether.csv` with its header when the scene has an intruder (or a lattice).
fn create(scene: &Scene, sim: &Sim, opts: &RunOptions) -> Result<Option<CsvStream>, RunError> {
    let s = if sim.tethers.len() > 1 {
        Some(
            CsvStream::create(
                &opts.out.join("tether.csv"),
                &lattice_tether_header(scene, sim),
                &lattice_tether_columns(sim.tethers.len())
                    .into_iter()
                    .chain(lane_columns(sim))
                    .collect::<Vec<_>>()
                    .iter()
                    .map(String::as_str)
                    .collect::<Vec<_>>(),
            )
            .map_err(io("creating tether.csv"))?,
        )
    } else if let Some(t) = sim.tethers.first() {
        let spring = format!("F_s = -k_s (y - y0), k_s = {} N/m, y0 = {} m", t.k_s, t.y0);
        let lane = lane_meaning(sim);
        let mut meaning: Vec<(&str, &str)> = vec![
            ("spring", &spring),
            ("y_m", "intruder height [m]"),
            ("spring_force_n", "F_s,y [N]"),
        ];
        meaning.extend(lane.as_deref().map(|m| ("lane", m)));
        let mut columns = vec!["t_s".to_string(), "y_m".into(), "spring_force_n".into()];
        columns.extend(lane_columns(sim));
        Some(
            CsvStream::create(
                &opts.out.join("tether.csv"),
                &header_comments(scene, sim, "tether", &meaning),
                &columns.iter().map(String::as_str).collect::<Vec<_>>(),
            )
            .map_err(io("creating tether.csv"))?,
        )
    } else {
        None
    };
    Ok(s)
}

/// Reopen `tether.csv`, cut back to its checkpointed length.
fn reopen(sim: &Sim, opts: &RunOptions, len: u64) -> Result<Option<CsvStream>, RunError> {
    let s = if sim.tethers.is_empty() {
        None
    } else {
        Some(
            CsvStream::resume(&opts.out.join("tether.csv"), len)
                .map_err(io("reopening tether.csv"))?,
        )
    };
    Ok(s)
}

/// The columns of the tether.csv of an intruder lattice: the per-sample means over the N
/// intruders under the single intruder's names (what the lift evaluation and the adaptive
/// stop read), the smallest surface gap, then every intruder's height and spring force.
fn lattice_tether_columns(n: usize) -> Vec<String> {
    let mut c: Vec<String> = ["t_s", "y_m", "spring_force_n", "min_gap_m"]
        .into_iter()
        .map(String::from)
        .collect();
    c.extend((1..=n).map(|k| format!("y_m_{k}")));
    c.extend((1..=n).map(|k| format!("spring_force_n_{k}")));
    c
}

/// Whether the intruders are held to their lanes in z.
fn has_lanes(sim: &Sim) -> bool {
    sim.tethers.first().is_some_and(|t| t.k_z > 0.0)
}

/// The lane columns: `dz_m`, `lane_force_n` for one intruder, `dz_m_k`, `lane_force_n_k` for
/// a lattice; none without a lane spring.
fn lane_columns(sim: &Sim) -> Vec<String> {
    let n = sim.tethers.len();
    match (has_lanes(sim), n) {
        (false, _) => vec![],
        (true, 1) => vec!["dz_m".into(), "lane_force_n".into()],
        (true, _) => (1..=n)
            .map(|k| format!("dz_m_{k}"))
            .chain((1..=n).map(|k| format!("lane_force_n_{k}")))
            .collect(),
    }
}

/// The header's line for the lane columns; `None` without a lane spring (the header is then
/// as before lane springs existed).
fn lane_meaning(sim: &Sim) -> Option<String> {
    match sim.tethers.first() {
        Some(t) if t.k_z > 0.0 => Some(format!(
            "F_z = -k_z (z - z0) on each intruder, k_z = {} N/m, z0 its site in the scene; dz_m: z - z0 (periodic minimum image) [m], lane_force_n: F_z [N], at the row's step",
            t.k_z
        )),
        _ => None,
    }
}

/// The lane offsets and forces of the intruders at this step (see [`lane_columns`]).
fn lane_values(sim: &Sim) -> Vec<String> {
    if !has_lanes(sim) {
        return vec![];
    }
    let z: Vec<(f64, f64)> = sim
        .tethers
        .iter()
        .map(|t| {
            let s = sim.state.slot_of_id[t.id as usize] as usize;
            let z = sim.state.kin[s].x.z;
            (t.lane_offset(z), t.lane_force(z))
        })
        .collect();
    z.iter()
        .map(|&(dz, _)| format!("{dz:e}"))
        .chain(z.iter().map(|&(_, f)| format!("{f:e}")))
        .collect()
}

fn lattice_tether_header(scene: &Scene, sim: &Sim) -> Vec<String> {
    let t = sim.tethers[0];
    let n = sim.tethers.len();
    let spring = format!(
        "F_s = -k_s (y - y0) on each of {n} intruders (lattice), k_s = {} N/m, y0 = {} m",
        t.k_s, t.y0
    );
    let lane = lane_meaning(sim);
    let mut meaning: Vec<(&str, &str)> = vec![
        ("spring", &spring),
        ("y_m", "mean height of the intruders [m]"),
        (
            "spring_force_n",
            "mean F_s,y over the intruders [N] (the series the lift and its SE come from)",
        ),
        (
            "min_gap_m",
            "smallest surface-to-surface distance between two intruders, periodic minimum image [m]",
        ),
        ("y_m_k", "height of intruder k (ids in order) [m]"),
        ("spring_force_n_k", "F_s,y on intruder k [N]"),
    ];
    meaning.extend(lane.as_deref().map(|m| ("lane", m)));
    header_comments(scene, sim, "tether", &meaning)
}

/// One row of a lattice's tether.csv (see [`lattice_tether_columns`]).
fn lattice_tether_row(sim: &Sim) -> Vec<String> {
    let each = &sim.tether_each;
    let n = each.len().max(1) as f64;
    let (fs, y) = each
        .iter()
        .fold((0.0, 0.0), |(a, b), &(f, y)| (a + f, b + y));
    let spheres: Vec<(glam::DVec3, f64)> = sim
        .tethers
        .iter()
        .map(|t| {
            let s = sim.state.slot_of_id[t.id as usize] as usize;
            (sim.state.kin[s].x, sim.state.radius[s])
        })
        .collect();
    let gap = crate::scene::intruder_lattice::min_surface_gap(&spheres, sim.model.lx, sim.model.lz)
        .unwrap_or(f64::INFINITY);
    let mut row = vec![
        format!("{:.10e}", sim.time()),
        format!("{:e}", y / n),
        format!("{:e}", fs / n),
        format!("{gap:e}"),
    ];
    row.extend(each.iter().map(|&(_, y)| format!("{y:e}")));
    row.extend(each.iter().map(|&(f, _)| format!("{f:e}")));
    row
}
