//! `granlift run`: step a scene to its duration, writing the outputs at their cadences,
//! checkpoints at a wall-clock cadence, at SIGINT and at the end.
//!
//! This module holds the entry ([`run`]), its options and its failure type, and the
//! `Runner` that the concept files below share:
//! - `start.rs`, a fresh run, a run `--from` another's state, or a resume from the checkpoint;
//! - `step_loop.rs`, the step loop only (fusion choice, signals, watchdog, adaptive stop,
//!   progress);
//! - `observers/`, every observer of a step's end, one file each (its cadence, its output
//!   stream with its header, what it records) and one registry line each, in run order;
//! - `accumulators.rs`, the observers' accumulators that a checkpoint carries;
//! - `checkpoint.rs`, writing the checkpoint and the files derived from the accumulators
//!   (`profiles.rs`: `profiles.csv`);
//! - `summary.rs`, `summary.json`;
//! - `streams.rs`, the open output streams and the header they share.

mod accumulators;
mod bulk_blocks;
mod checkpoint;
mod observers;
mod profiles;
mod start;
mod step_loop;
mod streams;
mod summary;

pub use accumulators::Observers;
pub use profiles::write_profiles;

use crate::output::summary::Summary;
use crate::scene::schema::Scene;
use crate::sim::Sim;
use crate::sim::checkpoint::CheckpointError;
use crate::systems::watchdog;
use accumulators::base_floor;
use start::{clear_for_fresh_run, fresh, resume};
use std::path::{Path, PathBuf};
use streams::Streams;

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub out: PathBuf,
    /// Override of `time.duration` [s].
    pub duration: Option<f64>,
    pub threads: usize,
    pub quiet: bool,
    /// Continue from the checkpoint in `out`.
    pub resume: bool,
    /// Stop (as if interrupted, with a checkpoint) after this many steps of this session;
    /// for tests of the resume path.
    pub stop_after_steps: Option<u64>,
    /// Start from the final state of another run (a run folder or checkpoint file) instead of
    /// the scene's packing; time continues from that state.
    pub from: Option<PathBuf>,
    /// Replace a run already in `out`: remove granlift's outputs there first (see
    /// [`crate::output::run_folder`]). Without it (and without `resume`) such a folder is
    /// refused.
    pub force: bool,
}

/// Why a run ended without finishing.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{0}")]
    Build(#[from] crate::world::BuildError),
    #[error("{0}")]
    Io(String),
    #[error("{0}")]
    Checkpoint(#[from] CheckpointError),
    #[error("the run was stopped by the watchdog: {0}\nThe last good checkpoint is kept in {1}.")]
    Watchdog(watchdog::Diagnosis, String),
    #[error("{0}")]
    Refused(String),
    /// The output folder holds a run and neither `--force` nor `--resume` was given (bad
    /// input, exit status 2).
    #[error("{0}")]
    Occupied(String),
    #[error(
        "interrupted at step {step} (t = {t:.4} s); a checkpoint is in {dir}.\nResume with: granlift run {scene} --resume --out {dir}"
    )]
    Interrupted {
        /// The signal that stopped the run (`None`: `--stop-after-steps`).
        signal: Option<i32>,
        step: u64,
        t: f64,
        dir: String,
        scene: String,
    },
}

fn io<E: std::fmt::Display>(what: &str) -> impl FnOnce(E) -> RunError + '_ {
    move |e| RunError::Io(format!("{what}: {e}"))
}

/// Every default of a scene written out, so `scene.ron` is the scene as run.
pub fn fill_defaults(scene: &Scene, sim_model: &crate::scene::Model) -> Scene {
    let mut s = scene.clone();
    s.neighbour.skin = Some(sim_model.skin);
    let half = 0.5 * s.time.duration;
    if s.output.profiles.bin.is_none() {
        s.output.profiles.bin = Some(0.5 * sim_model.d_ref);
    }
    if s.output.profiles.start.is_none() {
        s.output.profiles.start = Some(half);
    }
    if let Some(p) = s.probes.profiles.as_mut() {
        p.w.get_or_insert(sim_model.d_ref);
        p.start.get_or_insert(half);
    }
    if let Some(p) = s.probes.point.as_mut() {
        p.start.get_or_insert(half);
    }
    if let Some(p) = s.probes.w_study.as_mut() {
        p.start.get_or_insert(half);
    }
    if let Some(i) = s.intruder.as_mut() {
        i.x.get_or_insert(0.5 * s.domain.lx);
        i.z.get_or_insert(0.5 * s.domain.lz);
    }
    s
}

/// A run in progress: the scene as run (defaults filled), the simulation, the observers'
/// accumulators and the open output streams.
struct Runner<'a> {
    scene: Scene,
    scene_path: &'a Path,
    opts: &'a RunOptions,
    sim: Sim,
    obs: Observers,
    streams: Streams,
    floor: f64,
    bin: f64,
    profile_start: u64,
    interrupt: crate::app::interrupt::Interrupts,
    pcfg: crate::app::probes::ProbeConfig,
    /// The adaptive stop (`time.until_se`), if the scene sets one.
    stop: Option<crate::app::adaptive_stop::StopRule>,
}

/// Run a scene (validated) from scratch or from the checkpoint in `opts.out`.
pub fn run(mut scene: Scene, scene_path: &Path, opts: &RunOptions) -> Result<Summary, RunError> {
    if let Some(d) = opts.duration {
        scene.time.duration = d;
    }
    if !opts.resume {
        clear_for_fresh_run(scene_path, opts)?;
    }
    std::fs::create_dir_all(&opts.out).map_err(io("creating the output folder"))?;
    let interrupt = crate::app::interrupt::Interrupts::install();
    let model = crate::scene::resolve(&scene);
    let filled = fill_defaults(&scene, &model);
    let (sim, obs, streams) = if opts.resume {
        resume(&filled, opts)?
    } else {
        fresh(&filled, opts)?
    };
    let bin = filled.output.profiles.bin.unwrap_or(0.5 * sim.model.d_ref);
    let start_t = filled
        .output
        .profiles
        .start
        .unwrap_or(0.5 * filled.time.duration);
    let floor = base_floor(&filled, &sim);
    let filled_for_cfg = filled.clone();
    let dt_for_cfg = sim.model.dt;
    let mut r = Runner {
        profile_start: (start_t / sim.model.dt).round() as u64,
        scene: filled,
        scene_path,
        opts,
        sim,
        obs,
        streams,
        floor,
        bin,
        interrupt,
        pcfg: crate::app::probes::ProbeConfig::of(&filled_for_cfg, dt_for_cfg),
        stop: crate::app::adaptive_stop::StopRule::of(&filled_for_cfg),
    };
    r.drive()
}

/// The `summary.json` field of a run that its adaptive stop ended: `{step, target_se,
/// min_t_over_tau, min_avg_s}`.
pub const UNTIL_SE_STOP: &str = "until_se_stop";
