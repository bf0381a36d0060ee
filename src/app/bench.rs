//! `granlift bench`: particle-steps per second on a developed state, with the breakdown by
//! system, neighbours per particle and list rebuilds.
//!
//! The state comes from a checkpoint (`--from DIR`, a run folder of the same scene) or from an
//! untimed warm-up of `--warmup` seconds from the scene's initial packing. The timed steps
//! run with the scene's default diagnostic cadence (every `watchdog.every` steps), as a run
//! would, but write no files.
//!
//! `--ab-prefetch` measures what the contact scan's prefetch (`systems::prefetch`)
//! gains on this scene and machine within one process: the timed steps alternate it off and
//! on in windows of 10 steps in the order off, on, on, off (so a linear drift of the machine's
//! speed cancels), and the time per step is summed per setting over the steps that are
//! comparable: not the first 40 (caches and pages still cold), not a step that rebuilds the
//! lists and not a diagnostic step (both come at step counts of their own, which would
//! otherwise fall into one setting's windows more often than the other's). The prefetch
//! changes no bit, so both settings follow the same trajectory. On this project's noisy VM
//! an A/A run (the same code in both settings) reads 0.985–1.006.

use crate::scene::Scene;
use crate::sim::Sim;
use crate::sim::checkpoint;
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
    /// `systems::prefetch`).
    pub prefetch: bool,
    /// The contact kernel that ran (`avx512f`, `avx2`, `scalar`; `--kernel`).
    pub kernel: String,
    /// Timed steps whose end of step the contact pass did (one force block per thread, see
    /// `systems::contact_pass::fused_end`).
    pub end_in_contact_steps: u64,
    /// Per section with parallel passes (two or more threads): the passes' wall time, their
    /// critical path (Σ of the slowest part per pass) and each thread's busy time [s].
    pub thread_times: std::collections::BTreeMap<String, ThreadTimes>,
    /// Serial share, load imbalance, pass overhead and parallel efficiency of the timed
    /// steps (fractions of the wall time), when two or more threads ran (absent otherwise).
    pub thread_summary: Option<crate::sim::timing::ThreadSummary>,
    /// Round trip of a cache line between two threads [ns], before and after the timed
    /// steps, on two or more threads (`app::core_round_trip`; absent on one thread or where
    /// it could not be measured). On a VM it tells near vCPUs from far ones.
    pub core_round_trip_ns: Option<(f64, f64)>,
    /// The in-process comparison of `--ab-prefetch` (absent otherwise).
    pub ab_prefetch: Option<AbPrefetch>,
    #[serde(skip)]
    pub table: String,
}

/// Time per step with the prefetch off and on, from one `--ab-prefetch` run.
#[derive(Debug, Clone, Serialize)]
pub struct AbPrefetch {
    pub off_ms_per_step: f64,
    pub on_ms_per_step: f64,
    /// Steps counted per setting.
    pub off_steps: u64,
    pub on_steps: u64,
    /// Speed with the prefetch over speed without.
    pub on_over_off: f64,
}

/// The parallel passes of one section (see `sim::timing::Timers::thread_table`).
#[derive(Debug, Clone, Serialize)]
pub struct ThreadTimes {
    pub passes: u64,
    pub in_passes_s: f64,
    pub critical_s: f64,
    pub busy_s: Vec<f64>,
}

/// Windows of the A/B comparison, in steps.
const AB_WINDOW: u64 = 10;
/// Steps of the A/B comparison not counted at the start.
const AB_SKIP: u64 = 40;

/// The prefetch setting of timed step `k` of an A/B run: off, on, on, off, repeated.
fn ab_setting(k: u64) -> bool {
    matches!((k / AB_WINDOW) % 4, 1 | 2)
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

/// Time `steps` steps; with `ab_prefetch`, alternate the contact prefetch (see the module
/// doc).
pub fn bench(sim: &mut Sim, steps: u64, ab_prefetch: bool) -> BenchResult {
    let every = sim.scene.watchdog.every.max(1);
    let threads = rayon::current_num_threads();
    let round_trip = || {
        (threads >= 2)
            .then(crate::app::core_round_trip::round_trip_ns)
            .flatten()
    };
    let rtt_before = round_trip();
    sim.timers.reset();
    let r0 = sim.lists.rebuilds;
    let fused0 = sim.forces.fused_passes;
    let t_start = sim.time();
    let mut contacts = 0u64;
    let mut samples = 0u64;
    reset_peak_rss();
    let t0 = Instant::now();
    let prefetch_before = sim.lists.prefetch;
    let mut ab_s = [0.0f64; 2];
    let mut ab_n = [0u64; 2];
    for k in 0..steps {
        let setting = ab_setting(k);
        if ab_prefetch {
            sim.lists.prefetch = Some(setting);
        }
        let rebuilds_before = sim.lists.rebuilds;
        let t_step = Instant::now();
        let diag = (sim.state.step + 1).is_multiple_of(every) || k + 1 == steps;
        // the contact counts do not need a synchronous state; only the last step does
        if k + 1 == steps {
            sim.step(diag);
        } else {
            sim.step_fused(diag);
        }
        if ab_prefetch && k >= AB_SKIP && !diag && sim.lists.rebuilds == rebuilds_before {
            ab_s[setting as usize] += t_step.elapsed().as_secs_f64();
            ab_n[setting as usize] += 1;
        }
        if diag {
            contacts += sim.forces.contacts();
            samples += 1;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let core_round_trip_ns = rtt_before.zip(round_trip());
    sim.lists.prefetch = prefetch_before;
    let ab_prefetch = ab_prefetch.then(|| {
        let ms = |i: usize| 1e3 * ab_s[i] / ab_n[i].max(1) as f64;
        AbPrefetch {
            off_ms_per_step: ms(0),
            on_ms_per_step: ms(1),
            off_steps: ab_n[0],
            on_steps: ab_n[1],
            on_over_off: ms(0) / ms(1),
        }
    });
    let n = sim.state.n();
    let rebuilds = sim.lists.rebuilds - r0;
    BenchResult {
        scene: sim.scene.name.clone(),
        particles: n,
        steps,
        threads,
        wall_s: wall,
        particle_steps_per_s: n as f64 * steps as f64 / wall,
        rebuilds,
        steps_per_rebuild: steps as f64 / rebuilds.max(1) as f64,
        neighbours_per_particle: sim.lists.entries_per_particle(n),
        contacts_per_particle: contacts as f64 / samples.max(1) as f64 / n.max(1) as f64,
        start_time_s: t_start,
        mean_ux_m_s: sim.state.kin.iter().map(|k| k.v.x).sum::<f64>() / n.max(1) as f64,
        breakdown_s: sim.timers.pairs(wall).into_iter().collect(),
        thread_times: crate::sim::timing::SECTIONS
            .iter()
            .zip(&sim.timers.passes)
            .filter(|(_, p)| p.passes > 0)
            .map(|(name, p)| {
                let t = ThreadTimes {
                    passes: p.passes,
                    in_passes_s: p.wall,
                    critical_s: p.critical,
                    busy_s: p.busy.clone(),
                };
                (name.to_string(), t)
            })
            .collect(),
        thread_summary: (sim.timers.pass_threads() >= 2).then(|| sim.timers.thread_summary(wall)),
        peak_rss_mb: peak_rss_mb(),
        prefetch: sim.lists.prefetch_on(n),
        kernel: crate::systems::contact_pass::scan::simd_path().into(),
        end_in_contact_steps: sim.forces.fused_passes - fused0,
        core_round_trip_ns,
        ab_prefetch,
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
    let ab = match &r.ab_prefetch {
        Some(a) => format!(
            "A/B partner prefetch (windows off, on, on, off of {AB_WINDOW} steps; not counted: the first {AB_SKIP} steps, rebuild and diagnostic steps): off {:.3} ms/step ({} steps), on {:.3} ms/step ({} steps), speed on/off {:.4}\n",
            a.off_ms_per_step, a.off_steps, a.on_ms_per_step, a.on_steps, a.on_over_off
        ),
        None => String::new(),
    };
    let rtt = match r.core_round_trip_ns {
        Some((a, b)) => format!(
            "core-to-core round trip {a:.0} ns before, {b:.0} ns after the timed steps (one cache line between two threads; on a VM it shows how near the host placed the vCPUs)\n"
        ),
        None => String::new(),
    };
    format!(
        "granlift bench: scene {}, {} particles, {} steps from t = {:.3} s on {} thread(s)\n\
         {:.4e} particle-steps/s ({:.3} s wall)\n\
         neighbours/particle {:.2} (half list), contacts/particle {:.2}, {} rebuilds ({:.1} steps each), mean u_x {:.3} m/s, peak RSS {:.0} MB, partner prefetch {}, end of step in the contact pass on {} of {} steps\n{}{}{}",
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
        r.end_in_contact_steps,
        r.steps,
        rtt,
        ab,
        r.table
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ab_windows_run_off_on_on_off() {
        let w: Vec<bool> = (0..8).map(|k| ab_setting(k * AB_WINDOW)).collect();
        assert_eq!(w, [false, true, true, false, false, true, true, false]);
        // a window keeps its setting for all its steps
        assert!((10..20).all(ab_setting) && !(30..40).any(ab_setting));
    }
}
