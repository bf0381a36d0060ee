//! `granlift report speed-error`: what a faster setting costs in accuracy.
//!
//! Every setting (time step, integrator, skin) is run from the same developed state of the
//! small chute (`scenes/sweeps/quick_base.ron`, developed for its duration, 1 s) and compared with the finest
//! setting (dt = 1e-5 s, velocity Verlet, skin 0.4 d_p):
//! - restitution: a bed–bed head-on collision at 1 m/s started at 16 phases within a step;
//!   mean and largest |e − e_exact| (e_exact = 0.880034);
//! - profiles: bulk φ, mean u_x and the CG pressure at mid-height, averaged over `average`
//!   seconds (default 2 s) sampled every 5 ms;
//! - lift: F_lift/(m_I g_y) of intruders of the given sizes (default d_I = 2 d_p and 8 d_p)
//!   inserted into the same state, averaged over `lift_average` seconds after
//!   0.1 × `lift_average` (at least 5 ms, at most 1 s), with the standard error of
//!   [`crate::stats::average`] (integrated autocorrelation time, block cross-check) and
//!   T/τ; the error of a setting is its lift minus the first row's, with the combined SE of
//!   the two independent runs (the error bar on the error) and z = Δ/SE;
//! - wall time of the profile run (its sampling included);
//! - particle-steps/s: the median of [`TIMING_ROUNDS`] timed runs per setting of up to
//!   [`TIMING_STEPS`] steps without sampling, from the developed state after up to
//!   [`TIMING_WARMUP`] untimed steps, made after all the settings' physics and interleaved
//!   round by round (every setting once per round, every other round backwards), so that a slow spell of the machine
//!   falls on every setting alike instead of on the one that happened to run in it (single
//!   runs on the project's VMs scatter by ±15–30 % within minutes); and the speed in simulated
//!   time, particle-steps/s × dt / 1e-5 s, what decides the cost of a run of given duration.
//!
//! Two runs of the finest dt that differ only in the skin follow different trajectories
//! (summation order) and show the statistical noise floor of these short averages.

use crate::app::median::median;
use crate::probe::cg_profiles::plane_grid;
use crate::probe::frame::frame_of;
use crate::probe::slab::{SlabAccumulator, surface_and_bulk};
use crate::scene::schema::*;
use crate::sim::Sim;
use crate::sim::checkpoint::{Checkpoint, CheckpointMeta};
use std::path::Path;
use std::time::Instant;

/// Timed runs per setting; the reported particle-steps/s is their median.
pub const TIMING_ROUNDS: usize = 3;
/// Steps of one timed run: 3000 steps of the 2000-particle chute take ~0.4 s. A timed run
/// (with its warm-up) never goes beyond the steps the setting's profile run made from the
/// same state and checked for stability (`average` / dt: fewer in the tests' short reports).
pub const TIMING_STEPS: u64 = 3000;
/// Untimed steps before each timed run (the lists built, the caches warm); at most a tenth of
/// the profile run's steps.
pub const TIMING_WARMUP: u64 = 300;

/// One setting.
#[derive(Debug, Clone, Copy)]
pub struct Setting {
    pub dt: f64,
    pub sync: bool,
    pub skin: f64,
}

/// Measured figures of one setting.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct Row {
    pub label: String,
    pub e_mean_err: f64,
    pub e_max_err: f64,
    pub phi: f64,
    pub ux: f64,
    pub p_mid: f64,
    /// Per lift size: (lift, SE, T/τ).
    pub lifts: Vec<(f64, f64, f64)>,
    pub wall_s: f64,
    pub psps: f64,
    /// particle-steps/s × dt / 1e-5 s: simulated particle-time per wall time, in the units
    /// of the finest step.
    pub speed: f64,
    pub failed: Option<String>,
}

fn scene_with(base: &Scene, s: Setting) -> Scene {
    let mut sc = base.clone();
    sc.time.dt = s.dt;
    sc.time.unsafe_dt = true;
    sc.time.integrator = if s.sync {
        Integrator::Synchronized
    } else {
        Integrator::VelocityVerlet
    };
    sc.neighbour.skin = Some(s.skin);
    sc
}

fn checkpoint_of(sim: &mut Sim) -> Checkpoint {
    let history = sim.lists.export_history(&sim.state);
    let roll_history = sim.lists.export_roll_history(&sim.state);
    Checkpoint {
        meta: CheckpointMeta {
            version: crate::sim::checkpoint::VERSION,
            scene_hash: String::new(),
            step: sim.state.step,
            n: sim.state.n(),
            n_small: sim.state.n_small,
            n_glued: sim.state.glued.len(),
            n_history: history.len(),
            n_roll_history: roll_history.len(),
            rebuilds: sim.lists.rebuilds,
            last_build_step: sim.lists.last_build_step,
            common: [0.0; 3],
            advect: sim.lists.advect.clone(),
            spring_force: 0.0,
            streams: Default::default(),
            observers: serde_json::Value::Null,
            wall_s: 0.0,
            image: Vec::new(),
        },
        state: sim.state.clone(),
        history,
        roll_history,
        format: crate::sim::checkpoint::VERSION,
    }
}

/// Restitution of a bed–bed collision at 1 m/s for 16 start phases: (mean |Δe|, max |Δe|).
fn restitution_errors(s: Setting) -> Result<(f64, f64), String> {
    let (mut sum, mut max) = (0.0f64, 0.0f64);
    for k in 0..16 {
        let phase = (k as f64 + 0.5) / 16.0;
        let gap = (1.0 - phase) * s.dt;
        let text = format!(
            "Scene(name: \"e\", domain: Domain(lx: 0.3, lz: 0.3), gravity: Gravity(g: 0.0, theta_deg: 0.0),
             species: [Species(name: \"a\", diameter: 0.005, density: 2500.0)],
             contact: Contact(normal: Hertz(k_n: 6.41e4), damping: Eq8(gamma_n: 23.01), tangential: Eq9History(k_t: 18314.285714285714, gamma_t: 11.505, mu: 0.5)),
             particles: [Particle(species: \"a\", position: (0.1, 0.1, 0.1), velocity: (0.5, 0.0, 0.0)), Particle(species: \"a\", position: ({:e}, 0.1, 0.1), velocity: (-0.5, 0.0, 0.0))],
             time: Time(dt: {:e}, duration: 1.0, unsafe_dt: true, integrator: {}), neighbour: Neighbour(skin: {:e}))",
            0.105 + gap,
            s.dt,
            if s.sync { "Synchronized" } else { "VelocityVerlet" },
            s.skin
        );
        let (scene, _, _) =
            crate::scene::load_text(Path::new("<speed-error>"), text).map_err(|e| e.message)?;
        let mut sim = Sim::new(scene).map_err(|e| e.0)?;
        let mut touched = false;
        for _ in 0..20_000 {
            sim.step(false);
            let d = 0.005
                - (sim.state.kin[sim.state.slot_of_id[1] as usize].x
                    - sim.state.kin[sim.state.slot_of_id[0] as usize].x)
                    .length();
            if d > 0.0 {
                touched = true;
            } else if touched {
                break;
            }
        }
        let v = sim.state.kin[sim.state.slot_of_id[1] as usize].v.x
            - sim.state.kin[sim.state.slot_of_id[0] as usize].v.x;
        let err = (v - 0.8800343807891734).abs();
        sum += err;
        max = max.max(err);
    }
    Ok((sum / 16.0, max))
}

fn profile_run(
    base: &Scene,
    ck: &Checkpoint,
    s: Setting,
    average: f64,
) -> Result<(f64, f64, f64, f64), String> {
    let scene = scene_with(base, s);
    let mut sim = Sim::warm_start(scene, ck).map_err(|e| e.0)?;
    let steps = (average / s.dt).round() as u64;
    let every = ((0.005 / s.dt).round() as u64).max(1);
    let mut slab = SlabAccumulator::for_state(0.0025, &sim.state, 0.0);
    let (mut p_sum, mut p_n) = (0.0, 0usize);
    let (mut ux_sum, mut ux_n) = (0.0, 0usize);
    let t0 = Instant::now();
    for k in 1..=steps {
        let diag = k % every == 0;
        sim.step(diag);
        if diag {
            if let Err(d) =
                crate::systems::watchdog::check(&sim.scene, &sim.model, &sim.state, &sim.forces)
            {
                return Err(format!(
                    "unstable: {}",
                    d.message.chars().take(80).collect::<String>()
                ));
            }
            slab.sample(&sim.state, &sim.model, sim.time(), sim.model.gravity.y);
            ux_sum += sim.state.kin.iter().map(|k| k.v.x).sum::<f64>() / sim.state.n() as f64;
            ux_n += 1;
            let f = frame_of(&sim);
            for c in plane_grid(4, sim.model.lx, sim.model.lz, 0.045) {
                p_sum += f.at(c, 0.005).pressure();
                p_n += 1;
            }
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let rows = slab.rows(sim.model.lx * sim.model.lz);
    let (_, phi) = surface_and_bulk(&rows, 0.0, 0.005).unwrap_or((0.0, f64::NAN));
    let ux = ux_sum / ux_n.max(1) as f64;
    Ok((phi, ux, p_sum / p_n.max(1) as f64, wall))
}

/// The lift of a d_I = `d_over_dp` d_p intruder under setting `s`: (lift, SE, T/τ).
fn lift_run(
    base: &Scene,
    ck: &Checkpoint,
    s: Setting,
    d_over_dp: f64,
    average: f64,
) -> Result<(f64, f64, f64), String> {
    let mut scene = scene_with(base, s);
    scene.intruder = Some(Intruder {
        diameter: 0.005 * d_over_dp,
        density: 2500.0,
        y0: 0.045,
        k_s: 80.0,
        x: None,
        z: None,
        lattice: None,
        k_z: None,
    });
    let mut sim = Sim::warm_start(scene, ck).map_err(|e| e.0)?;
    // re-equilibration after the insertion: a tenth of the average, 5 ms to 1 s
    let skip = ((0.1 * average).clamp(0.005, 1.0) / s.dt).round() as u64;
    let steps = skip + (average / s.dt).round() as u64;
    let every = ((1e-4 / s.dt).round() as u64).max(1);
    let mut fs = vec![];
    for k in 1..=steps {
        sim.step(false);
        if k > skip && k % every == 0 {
            fs.push(sim.spring_force);
        }
    }
    let d = 0.005 * d_over_dp;
    let weight = 2500.0 * std::f64::consts::PI * d * d * d / 6.0 * sim.model.gravity.y.abs();
    let a = crate::stats::average(&fs, every as f64 * s.dt).ok_or("too few samples")?;
    Ok((1.0 - a.mean / weight, a.se / weight, a.t_over_tau))
}

/// The file in the output folder that keeps the settings measured so far (RON: the figures
/// may be NaN), written atomically after each setting.
pub const PROGRESS: &str = "speed-error-progress.ron";

/// What a kept setting was measured with: only the same base scene, plan and binary resume.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct ProgressKey {
    scene_hash: String,
    plan: String,
    commit: String,
}

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Progress {
    key: ProgressKey,
    rows: Vec<Row>,
}

/// Untimed and timed steps of a timed run of setting `s` (see [`TIMING_STEPS`]).
fn timing_steps(s: Setting, average: f64) -> (u64, u64) {
    let checked = ((average / s.dt).round() as u64).max(2);
    let warm = TIMING_WARMUP.min(checked / 10);
    (warm, TIMING_STEPS.min(checked - warm))
}

/// Particle-steps/s of the timed steps of setting `s` from `ck` ([`timing_steps`]), without
/// sampling.
fn timed_rate(base: &Scene, ck: &Checkpoint, s: Setting, average: f64) -> Result<f64, String> {
    let (warm, steps) = timing_steps(s, average);
    let mut sim = Sim::warm_start(scene_with(base, s), ck).map_err(|e| e.0)?;
    for _ in 0..warm {
        sim.step(false);
    }
    let t0 = Instant::now();
    for _ in 0..steps {
        sim.step(false);
    }
    Ok(sim.state.n() as f64 * steps as f64 / t0.elapsed().as_secs_f64())
}

/// Run the report; writes `<out>/speed-vs-error.md` and `<out>/speed-vs-error.svg`.
/// What the report measures: `average` [s] of each profile run, `lift_average` [s] of each
/// lift run, `lift_sizes` the intruders' d_I/d_p.
#[derive(Debug, Clone)]
pub struct Plan {
    pub average: f64,
    pub lift_average: f64,
    pub lift_sizes: Vec<f64>,
}

impl Plan {
    /// Bad input: an averaging time that is not a positive finite number of seconds, an
    /// intruder size outside [0.5, 9] d_p (the chute's box is 10 d_p wide).
    pub fn check(&self) -> Result<(), String> {
        for (what, v) in [
            ("--average", self.average),
            ("--lift-average", self.lift_average),
        ] {
            if !(v > 0.0 && v.is_finite() && v < 1e6) {
                return Err(format!(
                    "{what} must be a positive number of seconds, found {v}; allowed: (0, 1e6) s"
                ));
            }
        }
        match self
            .lift_sizes
            .iter()
            .find(|d| !(d.is_finite() && **d >= 0.5 && **d <= 9.0))
        {
            Some(d) => Err(format!(
                "--lift-sizes: d_I/d_p must be in [0.5, 9] (the intruder must fit the chute's box), found {d}"
            )),
            None => Ok(()),
        }
    }
}

pub fn report(base_path: &Path, out: &Path, plan: &Plan, quiet: bool) -> Result<Vec<Row>, String> {
    plan.check()?;
    let average = plan.average;
    let (base, _, _) = crate::scene::load(base_path).map_err(|e| e.message)?;
    if !quiet {
        eprintln!(
            "speed-error: developing {} for {} s (its duration)",
            base.name, base.time.duration
        );
    }
    let mut dev = Sim::new(base.clone()).map_err(|e| e.0)?;
    for _ in 0..(base.time.duration / dev.model.dt).round() as u64 {
        dev.step(false);
    }
    let ck = checkpoint_of(&mut dev);
    let mut settings = vec![];
    for dt in [1e-5, 2e-5, 3e-5, 5e-5] {
        for sync in [false, true] {
            settings.push(Setting {
                dt,
                sync,
                skin: 0.002,
            });
        }
    }
    settings.push(Setting {
        dt: 1e-5,
        sync: false,
        skin: 0.001,
    });
    settings.push(Setting {
        dt: 1e-5,
        sync: false,
        skin: 0.003,
    });
    // the settings measured so far, if an earlier report of the same scene, plan and binary
    // was interrupted: it resumes with the next setting
    let key = ProgressKey {
        scene_hash: crate::sim::checkpoint::scene_hash(&base),
        plan: format!("{plan:?}"),
        commit: crate::output::provenance::Provenance::current().git_commit,
    };
    let progress_path = out.join(PROGRESS);
    let mut done: Vec<Row> = std::fs::read_to_string(&progress_path)
        .ok()
        .and_then(|t| ron::from_str::<Progress>(&t).ok())
        .filter(|p| p.key == key)
        .map(|p| p.rows)
        .unwrap_or_default();
    std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
    let mut rows = vec![];
    for &s in &settings {
        let label = format!(
            "dt {:.0e} s, {}, skin {} mm",
            s.dt,
            if s.sync {
                "synchronized"
            } else {
                "velocity Verlet"
            },
            s.skin * 1e3
        );
        if let Some(k) = done.iter().position(|r| r.label == label) {
            if !quiet {
                eprintln!("speed-error: {label} (measured before, {PROGRESS})");
            }
            rows.push(done.remove(k));
            continue;
        }
        if !quiet {
            eprintln!("speed-error: {label}");
        }
        let mut r = Row {
            label,
            ..Default::default()
        };
        let res = (|| -> Result<(), String> {
            let (em, ex) = restitution_errors(s)?;
            r.e_mean_err = em;
            r.e_max_err = ex;
            let (phi, ux, p, wall) = profile_run(&base, &ck, s, average)?;
            (r.phi, r.ux, r.p_mid, r.wall_s) = (phi, ux, p, wall);
            for &d in &plan.lift_sizes {
                r.lifts.push(lift_run(&base, &ck, s, d, plan.lift_average)?);
            }
            Ok(())
        })();
        if let Err(e) = res {
            r.failed = Some(e);
        }
        rows.push(r);
        let p = Progress {
            key: key.clone(),
            rows: rows.clone(),
        };
        let text = ron::ser::to_string(&p).map_err(|e| e.to_string())?;
        crate::output::atomic::write_atomic(&progress_path, text.as_bytes())
            .map_err(|e| format!("writing {}: {e}", progress_path.display()))?;
    }
    if !quiet {
        eprintln!(
            "speed-error: timing, {TIMING_ROUNDS} rounds of up to {TIMING_STEPS} steps per setting"
        );
    }
    let mut rates = vec![Vec::with_capacity(TIMING_ROUNDS); rows.len()];
    for round in 0..TIMING_ROUNDS {
        // every other round backwards, so that no setting always comes first in a round
        let order: Vec<usize> = if round % 2 == 0 {
            (0..rows.len()).collect()
        } else {
            (0..rows.len()).rev().collect()
        };
        for i in order {
            if rows[i].failed.is_some() {
                continue;
            }
            match timed_rate(&base, &ck, settings[i], average) {
                Ok(x) => rates[i].push(x),
                Err(e) => rows[i].failed = Some(e),
            }
        }
    }
    for ((s, r), v) in settings.iter().zip(&mut rows).zip(&mut rates) {
        if r.failed.is_none() {
            r.psps = median(v);
            r.speed = r.psps * s.dt / 1e-5;
        }
    }
    let about = format!(
        "`{}` ({} particles, developed {} s)",
        base_path.display(),
        dev.state.n(),
        base.time.duration
    );
    write(out, &rows, plan, &about)?;
    Ok(rows)
}

fn write(out: &Path, rows: &[Row], plan: &Plan, about: &str) -> Result<(), String> {
    let (average, lift_average) = (plan.average, plan.lift_average);
    // the step's team is as large as the pool the report runs in (one thread from the CLI)
    let threads = rayon::current_num_threads();
    std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
    let f = &rows[0];
    let rel = |a: f64, b: f64| if b != 0.0 { (a - b) / b } else { f64::NAN };
    let mut md = String::from("# Speed against error\n\n");
    md += &format!(
        "Generated by `granlift report speed-error` (granlift {}) on this machine, {threads} thread(s). Every setting starts from the same developed state of \
         {about}; profiles are averaged over {average} s, lift forces over {lift_average} s after a tenth of that (5 ms to 1 s) \
         with the standard error of the integrated autocorrelation time (`stats::average`) and T/τ. \
         Errors are relative to the first row (dt = 1e-5 s, velocity Verlet, skin 2 mm). The two skin rows only change the summation order, \
         so their differences from the first row are the statistical noise of these averages. A lift error is given with the combined SE \
         of the two runs and z = Δ/SE: |z| < 2 is not resolved. *particle-steps/s* is the median of {TIMING_ROUNDS} timed runs of up to {TIMING_STEPS} steps per setting (no sampling, \
         after up to {TIMING_WARMUP} untimed steps from the same state), the settings interleaved round by round, every other round \
         backwards, so that a slow spell of the machine falls on all of them alike; *wall* is the profile run's, its sampling included. *speed* is particle-steps/s × \
         dt / 1e-5 s (simulated particle-time per wall time in units of the finest step): what a run of given duration costs.\n\n",
        env!("CARGO_PKG_VERSION")
    );
    md += &format!(
        "Made by: `{}`.\n\n",
        crate::output::provenance::Provenance::with_threads(threads).header_line_with_threads()
    );
    let mut head = String::from(
        "| setting | particle-steps/s | speed | wall (s) | mean \\|Δe\\| | max \\|Δe\\| | φ | Δφ/φ | u_x (m/s) | Δu_x/u_x | P mid (Pa) | ΔP/P |",
    );
    for d in &plan.lift_sizes {
        head += &format!(" lift d={d} ± SE (T/τ) | Δlift d={d} ± SE (z) |");
    }
    md += &head;
    md += "\n";
    md += &"|---".repeat(12 + 2 * plan.lift_sizes.len());
    md += "|\n";
    for (k, r) in rows.iter().enumerate() {
        if let Some(e) = &r.failed {
            md += &format!(
                "| {} |{} {} |\n",
                r.label,
                " — |".repeat(11 + 2 * plan.lift_sizes.len()),
                e.replace('|', "/")
            );
            continue;
        }
        md += &format!(
            "| {} | {:.3e} | {:.3e} | {:.1} | {:.1e} | {:.1e} | {:.4} | {:+.2e} | {:.4} | {:+.2e} | {:.1} | {:+.2e} |",
            r.label,
            r.psps,
            r.speed,
            r.wall_s,
            r.e_mean_err,
            r.e_max_err,
            r.phi,
            rel(r.phi, f.phi),
            r.ux,
            rel(r.ux, f.ux),
            r.p_mid,
            rel(r.p_mid, f.p_mid),
        );
        for (j, &(l, se, tt)) in r.lifts.iter().enumerate() {
            md += &format!(" {l:.3} ± {se:.3} ({tt:.0}) |");
            match f.lifts.get(j) {
                Some(&(l0, se0, _)) if k > 0 => {
                    let (d, c) = (l - l0, se.hypot(se0));
                    md += &format!(" {d:+.3} ± {c:.3} ({:+.1}) |", d / c);
                }
                _ => md += " (reference) |",
            }
        }
        md += "\n";
    }
    md += "\n![speed against error](speed-vs-error.svg)\n";
    crate::output::atomic::write_atomic(&out.join("speed-vs-error.md"), md.as_bytes())
        .map_err(|e| e.to_string())?;
    use crate::app::plot::{Figure, Series, draw};
    use plotters::style::RGBColor;
    let pts = |sync: bool, f: &dyn Fn(&Row) -> f64| -> Vec<(f64, f64, f64)> {
        // the first row is the reference (zero error by definition)
        rows.iter()
            .skip(1)
            .filter(|r| {
                r.failed.is_none()
                    && r.label
                        .contains(if sync { "synchronized" } else { "Verlet" })
            })
            .map(|r| (r.speed / 1e6, f(r).max(1e-6).log10(), 0.0))
            .collect()
    };
    let fig = Figure {
        title: "Speed against error (relative to dt = 1e-5 s)".into(),
        x_label: format!("speed: million particle-steps/s × dt / 1e-5 s ({threads} thread(s))"),
        y_label: "log10 error (relative; |Δe| absolute)".into(),
        series: vec![
            Series::Points {
                label: "|Δu_x|/u_x, velocity Verlet".into(),
                xy: pts(false, &|r| rel(r.ux, f.ux).abs()),
                color: RGBColor(0, 0, 0),
                filled: true,
            },
            Series::Points {
                label: "|Δu_x|/u_x, synchronized".into(),
                xy: pts(true, &|r| rel(r.ux, f.ux).abs()),
                color: RGBColor(0, 0, 0),
                filled: false,
            },
            Series::Points {
                label: "mean |Δe|, velocity Verlet".into(),
                xy: pts(false, &|r| r.e_mean_err),
                color: RGBColor(200, 30, 30),
                filled: true,
            },
            Series::Points {
                label: "mean |Δe|, synchronized".into(),
                xy: pts(true, &|r| r.e_mean_err),
                color: RGBColor(200, 30, 30),
                filled: false,
            },
            Series::Points {
                label: "|ΔP|/P, velocity Verlet".into(),
                xy: pts(false, &|r| rel(r.p_mid, f.p_mid).abs()),
                color: RGBColor(30, 90, 200),
                filled: true,
            },
        ],
    };
    draw(&out.join("speed-vs-error.svg"), &fig)
}

#[cfg(test)]
mod tests {
    #[test]
    fn timed_runs_stay_within_the_checked_profile_run() {
        let s = |dt| super::Setting {
            dt,
            sync: false,
            skin: 0.002,
        };
        // the report's 2 s: the full counts
        assert_eq!(super::timing_steps(s(5e-5), 2.0), (300, 3000));
        // a test's 0.01 s at dt = 5e-5 s: 200 steps checked, 20 + 180 timed
        assert_eq!(super::timing_steps(s(5e-5), 0.01), (20, 180));
        assert_eq!(super::timing_steps(s(1e-5), 0.01), (100, 900));
    }
}
