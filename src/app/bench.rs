//! `granlift bench`: particle-steps per second on a developed state, with the breakdown by
//! system, neighbours per particle and list rebuilds.
//!
//! The state comes from a checkpoint (`--from DIR`, a run folder of the same scene) or from an
//! untimed warm-up of `--warmup` seconds from the scene's initial packing. The timed steps
//! run with the scene's default diagnostic cadence (every `watchdog.every` steps), as a run
//! would, but write no files.

use crate::output::checkpoint;
use crate::output::timing::Timers;
use crate::scene::Scene;
use crate::sim::Sim;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// Result of a benchmark.
#[derive(Debug, Clone, Serialize)]
pub struct BenchResult {
    pub scene: String,
    pub particles: usize,
    pub steps: u64,
    pub threads: usize,
    pub wall_s: f64,
    pub particle_steps_per_s: f64,
    pub rebuilds: u64,
    pub steps_per_rebuild: f64,
    pub neighbours_per_particle: f64,
    pub contacts_per_particle: f64,
    pub start_time_s: f64,
    pub mean_ux_m_s: f64,
    /// Seconds per section.
    pub breakdown_s: std::collections::BTreeMap<String, f64>,
    /// Peak resident memory of the process during the timed steps [MB] (Linux VmHWM, reset
    /// before the timed steps, so set-up transients such as a scene's particle list are out).
    pub peak_rss_mb: Option<f64>,
    /// Whether the contact scan prefetched its partners (large scenes, see
    /// `systems::contact::prefetch`).
    pub prefetch: bool,
    #[serde(skip)]
    pub table: String,
}

/// Prepare the developed state.
pub fn prepare(scene: &Scene, from: Option<&Path>, warmup_s: f64) -> Result<Sim, String> {
    let mut sim = match from {
        Some(dir) => {
            let ck = checkpoint::read_for(&checkpoint::path_of(dir), scene)
                .map_err(|e| e.to_string())?;
            if ck.meta.scene_hash != checkpoint::scene_hash(scene) {
                eprintln!(
                    "note: the checkpoint was written by a different scene; using its particles anyway"
                );
            }
            Sim::from_checkpoint(scene.clone(), &ck).map_err(|e| e.to_string())?
        }
        None => Sim::new(scene.clone()).map_err(|e| e.to_string())?,
    };
    let warm = (warmup_s / sim.model.dt).round() as u64;
    for k in 0..warm {
        if k + 1 == warm {
            sim.step(false);
        } else {
            sim.step_fused(false);
        }
    }
    Ok(sim)
}

/// Time `steps` steps.
pub fn bench(sim: &mut Sim, steps: u64) -> BenchResult {
    let every = sim.scene.watchdog.every.max(1);
    sim.timers = Timers::default();
    let r0 = sim.lists.rebuilds;
    let t_start = sim.time();
    let mut contacts = 0u64;
    let mut samples = 0u64;
    reset_peak_rss();
    let t0 = Instant::now();
    for k in 0..steps {
        let diag = (sim.state.step + 1).is_multiple_of(every) || k + 1 == steps;
        // the contact counts do not need a synchronous state; only the last step does
        if k + 1 == steps {
            sim.step(diag);
        } else {
            sim.step_fused(diag);
        }
        if diag {
            contacts += sim.forces.contacts();
            samples += 1;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let n = sim.state.n();
    let rebuilds = sim.lists.rebuilds - r0;
    BenchResult {
        scene: sim.scene.name.clone(),
        particles: n,
        steps,
        threads: rayon::current_num_threads(),
        wall_s: wall,
        particle_steps_per_s: n as f64 * steps as f64 / wall,
        rebuilds,
        steps_per_rebuild: steps as f64 / rebuilds.max(1) as f64,
        neighbours_per_particle: sim.lists.entries_per_particle(n),
        contacts_per_particle: contacts as f64 / samples.max(1) as f64 / n.max(1) as f64,
        start_time_s: t_start,
        mean_ux_m_s: sim.state.v.iter().map(|v| v.x).sum::<f64>() / n.max(1) as f64,
        breakdown_s: sim.timers.pairs(wall).into_iter().collect(),
        peak_rss_mb: peak_rss_mb(),
        prefetch: sim.lists.prefetch_on(n),
        table: sim.timers.table(wall),
    }
}

/// Reset the peak resident set size to the current one (Linux: `5` into clear_refs); a no-op
/// where that is not available.
pub fn reset_peak_rss() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// Peak resident set size of this process [MB], from /proc/self/status (Linux).
pub fn peak_rss_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// The human-readable report.
pub fn report(r: &BenchResult) -> String {
    format!(
        "granlift bench: scene {}, {} particles, {} steps from t = {:.3} s on {} thread(s)\n\
         {:.4e} particle-steps/s ({:.3} s wall)\n\
         neighbours/particle {:.2} (half list), contacts/particle {:.2}, {} rebuilds ({:.1} steps each), mean u_x {:.3} m/s, peak RSS {:.0} MB, partner prefetch {}\n{}",
        r.scene,
        r.particles,
        r.steps,
        r.start_time_s,
        r.threads,
        r.particle_steps_per_s,
        r.wall_s,
        r.neighbours_per_particle,
        r.contacts_per_particle,
        r.rebuilds,
        r.steps_per_rebuild,
        r.mean_ux_m_s,
        r.peak_rss_mb.unwrap_or(f64::NAN),
        if r.prefetch { "on" } else { "off" },
        r.table
    )
}
