//! `granlift sweep SWEEP.ron [--out DIR] [--jobs N]`: the lift experiment over intruder sizes,
//! density ratios, chute angles, heights and seeds.
//!
//! For every (θ, seed) the base scene is developed once from its packing (`dev`), then a
//! reference run continues it with the point probe at y0 for every d_I of the sweep and the CG
//! profiles (`ref`). Every case starts from the developed state with its intruder inserted
//! (warm-up reuse), discards `equilibrate` seconds, and measures for `measure` seconds.
//! Developed states are cached by the hash of their scene under `<out>/../cache/` (or
//! `--cache`), so a later sweep with the same base reuses them.
//!
//! Runs are subprocesses of this binary, `jobs` at a time, each with `threads` threads.
//! Resumable: a finished run (its `summary.json` records all steps) is skipped, an interrupted
//! one (a checkpoint, no complete summary) continues with `--resume`. Results: `sweep.csv`
//! (one row per case), `lift_<case>.json`, and the figures (`granlift plot`).

use crate::app::sweep_check;
use crate::lift::experiment::{LiftResult, evaluate};
use crate::output::atomic::write_atomic;
use crate::scene::schema::*;
use crate::scene::{SceneError, load, to_ron};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::Command;

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    pub name: String,
    /// Base scene without intruder, relative to the sweep file.
    pub base: String,
    /// d_I/d_p values.
    pub d_over_dp: Vec<f64>,
    /// ρ_I/ρ_p values.
    #[serde(default = "one")]
    pub rho_ratio: Vec<f64>,
    /// Chute angles [°]; default: the base scene's.
    #[serde(default)]
    pub theta_deg: Vec<f64>,
    /// Spring heights y0 [m].
    #[serde(default = "y_default")]
    pub y0: Vec<f64>,
    /// Seeds of the base packing.
    #[serde(default = "seed_default")]
    pub seeds: Vec<u64>,
    /// Development time of the reference flow from the packing, settling included [s].
    pub develop: f64,
    /// Discarded time after inserting the intruder [s].
    pub equilibrate: f64,
    /// Measured time per case [s].
    pub measure: f64,
    /// Measured time of the reference run [s].
    pub reference_measure: f64,
    /// Tether stiffness [N/m].
    #[serde(default = "ks_default")]
    pub k_s: f64,
    /// Point-probe cadence [steps].
    #[serde(default = "probe_default")]
    pub probe_every: u64,
    /// Scale Σ of van der Vaart's Saffman term (S = Σ ρ_p g_y d_p²); default π/6.
    #[serde(default)]
    pub vdv_sigma: Option<f64>,
}

fn one() -> Vec<f64> {
    vec![1.0]
}
fn y_default() -> Vec<f64> {
    vec![0.1]
}
fn seed_default() -> Vec<u64> {
    vec![1]
}
fn ks_default() -> f64 {
    80.0
}
fn probe_default() -> u64 {
    1000
}

/// One intruder case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub d: f64,
    pub rho: f64,
    pub theta: f64,
    pub y0: f64,
    pub seed: u64,
}

impl Case {
    pub fn tag(&self) -> String {
        format!(
            "d{}_r{}_th{}_y{}_s{}",
            self.d, self.rho, self.theta, self.y0, self.seed
        )
    }
}

/// Sweep options from the command line.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Only print the run folders (developed states, references, cases) and stop.
    pub plan: bool,
    pub out: PathBuf,
    pub jobs: usize,
    pub threads: usize,
    pub cache: Option<PathBuf>,
    pub quiet: bool,
    /// `--set` arguments: `sweep.KEY=VALUE` changes the sweep file, any other key the base
    /// scene (and so every scene derived from it, and their cache hashes).
    pub sets: Vec<String>,
    /// `--allow-large`, passed on to every run.
    pub allow_large: bool,
}

fn hash_of(scene: &Scene) -> String {
    crate::output::checkpoint::scene_hash(scene)[..16].to_string()
}

/// Read a sweep file (no overrides, no validation).
pub fn load_sweep(path: &Path) -> Result<Sweep, String> {
    load_sweep_with(path, &[]).map_err(|e| format!("{:?}", miette::Report::new(e)))
}

/// Read a sweep file with `sweep.*` overrides (given without the `sweep.` prefix), its own
/// numbers validated.
pub fn load_sweep_with(path: &Path, sets: &[String]) -> Result<Sweep, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        message: format!("cannot read sweep file {}: {e}", path.display()),
        src: None,
        span: None,
        label: String::new(),
        help: None,
        others: vec![],
    })?;
    let p = load::patch(path, text, sets)?;
    let sw = load::ron_options()
        .from_str::<Sweep>(&p.src.text)
        .map_err(|e| load::attribute_parse_error(load::ron_error(&p.src, &e), &p))?;
    load::report(&p, sweep_check::check_numbers(&sw))?;
    Ok(sw)
}

/// The `--set` arguments for the sweep file (`sweep.` stripped) and for the base scene.
fn split_sets(sets: &[String]) -> (Vec<String>, Vec<String>) {
    let (sweep, base): (Vec<&String>, Vec<&String>) = sets
        .iter()
        .partition(|a| a.trim_start().starts_with("sweep."));
    (
        sweep
            .into_iter()
            .map(|a| a.trim_start()["sweep.".len()..].to_string())
            .collect(),
        base.into_iter().cloned().collect(),
    )
}

/// The sweep file and its base scene, both with their overrides and validated, and every
/// scene the sweep derives from them checked: all the input problems before anything runs.
pub fn load_inputs(path: &Path, opts: &SweepOptions) -> Result<(Sweep, Scene), SceneError> {
    let (sweep_sets, base_sets) = split_sets(&opts.sets);
    let sw = load_sweep_with(path, &sweep_sets)?;
    let base_path = path.parent().unwrap_or(Path::new(".")).join(&sw.base);
    let lo = load::LoadOptions {
        sets: base_sets,
        allow_large: opts.allow_large,
    };
    let (base, _, _) = load::load_with(&base_path, &lo)?;
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let p = load::patch(path, text, &sweep_sets)?;
    load::report(&p, sweep_check::check_scenes(&sw, &base))?;
    Ok((sw, base))
}

/// The cases of a sweep.
pub fn cases(sw: &Sweep, base: &Scene) -> Vec<Case> {
    let thetas = if sw.theta_deg.is_empty() {
        vec![base.gravity.theta_deg]
    } else {
        sw.theta_deg.clone()
    };
    let mut v = vec![];
    for &theta in &thetas {
        for &seed in &sw.seeds {
            for &y0 in &sw.y0 {
                for &rho in &sw.rho_ratio {
                    for &d in &sw.d_over_dp {
                        v.push(Case {
                            d,
                            rho,
                            theta,
                            y0,
                            seed,
                        });
                    }
                }
            }
        }
    }
    v
}

fn d_p(base: &Scene) -> f64 {
    crate::scene::resolve(base).d_ref
}

/// The developing run of (θ, seed).
pub fn dev_scene(sw: &Sweep, base: &Scene, theta: f64, seed: u64) -> Scene {
    let mut s = base.clone();
    s.name = format!("{}_dev_th{theta}_s{seed}", base.name);
    s.seed = seed;
    s.gravity.theta_deg = theta;
    s.time.duration = sw.develop;
    s.intruder = None;
    s.probes = Probes::default();
    s.output.frames = None;
    s.output.profiles.start = Some(0.5 * sw.develop);
    s
}

/// The reference run of (θ, seed): point probes for every d_I and y0, CG profiles.
pub fn ref_scene(sw: &Sweep, base: &Scene, theta: f64, seed: u64, y0: f64) -> Scene {
    let mut s = dev_scene(sw, base, theta, seed);
    s.name = format!("{}_ref_th{theta}_s{seed}_y{y0}", base.name);
    s.time.duration = sw.develop + sw.reference_measure;
    s.output.profiles.start = Some(sw.develop);
    let dp = d_p(base);
    s.probes.profiles = Some(CgProfiles {
        w: Some(dp),
        centres: 4,
        every: sw.probe_every,
        start: Some(sw.develop),
    });
    s.probes.point = Some(PointProbe {
        every: sw.probe_every,
        reference_diameters: sw.d_over_dp.iter().map(|d| d * dp).collect(),
        y: Some(y0),
        start: Some(sw.develop),
        histogram_bin_pa: 50.0,
    });
    // Fig. 3: σ_yy and T against the CG radius at y0 (radii that fit the box)
    let half = 0.5 * base.domain.lx.min(base.domain.lz);
    let w_d: Vec<f64> = [0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0]
        .into_iter()
        .filter(|w| w * dp + dp < half)
        .collect();
    s.probes.w_study = Some(WStudy {
        y: y0,
        w_d,
        every: sw.probe_every,
        centres: 4,
        start: Some(sw.develop),
    });
    s
}

/// An intruder case.
pub fn case_scene(sw: &Sweep, base: &Scene, c: &Case) -> Scene {
    let mut s = dev_scene(sw, base, c.theta, c.seed);
    s.name = format!("{}_{}", base.name, c.tag());
    let dp = d_p(base);
    let rho_p = crate::scene::resolve(base).rho_ref;
    let t0 = sw.develop + sw.equilibrate;
    s.time.duration = t0 + sw.measure;
    s.intruder = Some(Intruder {
        diameter: c.d * dp,
        density: c.rho * rho_p,
        y0: c.y0,
        k_s: sw.k_s,
        x: None,
        z: None,
    });
    s.output.profiles.start = Some(t0);
    s.output.tether_every = 10;
    s.probes.point = Some(PointProbe {
        every: sw.probe_every,
        reference_diameters: vec![],
        y: None,
        start: Some(t0),
        histogram_bin_pa: 50.0,
    });
    s
}

/// Whether a run folder holds a finished run of `scene`.
fn finished(dir: &Path, scene: &Scene) -> bool {
    let Ok(t) = std::fs::read_to_string(dir.join("summary.json")) else {
        return false;
    };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(&t) else {
        return false;
    };
    let steps = (scene.time.duration / scene.time.dt).round() as u64;
    v["steps"].as_u64() == Some(steps)
}

/// A run to do: its scene file, folder, and the folder it starts from.
struct Job {
    label: String,
    scene: PathBuf,
    out: PathBuf,
    from: Option<PathBuf>,
}

fn prepare(
    scene: &Scene,
    dir: &Path,
    from: Option<PathBuf>,
    label: String,
) -> Result<Option<Job>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let file = dir.join("input.ron");
    write_atomic(&file, to_ron(scene).as_bytes()).map_err(|e| e.to_string())?;
    if finished(dir, scene) {
        return Ok(None);
    }
    Ok(Some(Job {
        label,
        scene: file,
        out: dir.to_path_buf(),
        from,
    }))
}

/// Run jobs, `jobs` at a time; returns the failures.
fn run_jobs(list: Vec<Job>, opts: &SweepOptions) -> Vec<String> {
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("granlift"));
    let mut pending = list.into_iter();
    let mut running: Vec<(String, std::process::Child)> = vec![];
    let mut failures = vec![];
    loop {
        while running.len() < opts.jobs.max(1) {
            let Some(j) = pending.next() else { break };
            let mut cmd = Command::new(&exe);
            cmd.arg("run")
                .arg(&j.scene)
                .arg("--out")
                .arg(&j.out)
                .arg("--quiet")
                .arg("--threads")
                .arg(opts.threads.to_string());
            if opts.allow_large {
                cmd.arg("--allow-large");
            }
            if j.out.join("checkpoint.bin").exists() && j.out.join("thermo.csv").exists() {
                cmd.arg("--resume");
            } else if let Some(f) = &j.from {
                cmd.arg("--from").arg(f);
            }
            if !opts.quiet {
                eprintln!("sweep: start {}", j.label);
            }
            match cmd.stderr(std::process::Stdio::piped()).spawn() {
                Ok(c) => running.push((j.label, c)),
                Err(e) => failures.push(format!("{}: cannot start: {e}", j.label)),
            }
        }
        if running.is_empty() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
        let mut k = 0;
        while k < running.len() {
            if let Ok(Some(st)) = running[k].1.try_wait() {
                let (label, child) = running.remove(k);
                let err = child
                    .wait_with_output()
                    .map(|o| String::from_utf8_lossy(&o.stderr).to_string())
                    .unwrap_or_default();
                if st.success() {
                    if !opts.quiet {
                        eprintln!("sweep: done {label}");
                    }
                } else {
                    failures.push(format!("{label}: {err}"));
                }
            } else {
                k += 1;
            }
        }
    }
    failures
}

/// Columns of `sweep.csv`.
pub const COLUMNS: &str = "d_over_dp,rho_i_over_rho_p,theta_deg,y0_m,seed,lift,lift_se,spring_over_weight,dp_over_p0,dt_over_t0,eq32_33,f_bn_over_weight,jing,vdv_b130,vdv_b93,archimedes,phi,phi_i,i_theta,mu_bulk,neutral_rho_i_over_rho_p,window_start_s,window_end_s,averaging_s,flow_steady";

fn csv_row(r: &LiftResult) -> String {
    let o = |v: Option<f64>| v.map(|x| format!("{x:.6e}")).unwrap_or_default();
    format!(
        "{},{},{},{},{},{:.6e},{:.6e},{:.6e},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.4},{:.4},{:.4},{}",
        r.d_over_dp,
        r.rho_i_over_rho_p,
        r.theta_deg,
        r.y0_m,
        r.seed,
        r.lift,
        r.lift_se,
        r.spring_over_weight,
        o(r.dp_over_p0),
        o(r.dt_over_t0),
        o(r.eq33),
        o(r.f_bn_over_weight),
        o(r.jing),
        o(r.vdv_b130),
        o(r.vdv_b93),
        o(r.archimedes),
        o(r.phi),
        o(r.phi_i),
        o(r.i_theta),
        o(r.mu_bulk),
        o(r.neutral_rho_i_over_rho_p),
        r.window_s[0],
        r.window_s[1],
        r.window_s[1] - r.window_s[0],
        r.flow_steady
    )
}

/// Write `sweep.csv` from the results (sorted by the case parameters).
pub fn write_table(out: &Path, sw: &Sweep, results: &[LiftResult]) -> std::io::Result<()> {
    let mut s = format!(
        "# granlift {} sweep {}: one row per case; forces normalised by m_I g_y\n",
        env!("CARGO_PKG_VERSION"),
        sw.name
    );
    s += "# lift = F_lift/(m_I g_y) = 1 - <F_s,y>/(m_I g_y), lift_se its block-averaging standard error; spring_over_weight = -<F_s,y>/(m_I g_y) (paper's F_s, Fig. 6)\n";
    s += "# dp_over_p0, dt_over_t0: intruder run minus reference run at the intruder position; eq32_33 = (2 - exp(-dT/T0 + dP/P0)) rho_p/rho_I\n";
    s += &format!(
        "# jing: Eq. (7) times phi; vdv_*: van der Vaart Eq. (5)-(6) with phi_I from the radical Voronoi cell, Saffman scale Sigma = {:.6} (S = Sigma rho_p g_y d_p^2)\n",
        sw.vdv_sigma.unwrap_or(std::f64::consts::PI / 6.0)
    );
    s += COLUMNS;
    s += "\n";
    let mut rs: Vec<&LiftResult> = results.iter().collect();
    rs.sort_by(|a, b| {
        (a.theta_deg, a.y0_m, a.rho_i_over_rho_p, a.d_over_dp, a.seed)
            .partial_cmp(&(b.theta_deg, b.y0_m, b.rho_i_over_rho_p, b.d_over_dp, b.seed))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    for r in &rs {
        s += &csv_row(r);
        s += "\n";
    }
    let (pts, fit) = crate::lift::experiment::fit_a_over(rs.iter().copied());
    if let Some((a, se)) = fit {
        s += &format!(
            "# Eq. (29) fit over the {} cases: F_s = F_bn / a, a = {a:.4} +- {se:.4} (paper: 0.55 +- 0.035)\n",
            pts.len()
        );
    }
    write_atomic(&out.join("sweep.csv"), s.as_bytes())
}

/// Run (or continue) a sweep.
pub fn run_sweep(path: &Path, opts: &SweepOptions) -> Result<Vec<LiftResult>, String> {
    let (sw, base) =
        load_inputs(path, opts).map_err(|e| format!("{:?}", miette::Report::new(e)))?;
    std::fs::create_dir_all(&opts.out).map_err(|e| e.to_string())?;
    let cache = opts
        .cache
        .clone()
        .unwrap_or_else(|| opts.out.parent().unwrap_or(Path::new(".")).join("cache"));
    let all = cases(&sw, &base);
    // 1. developed states, cached by scene hash
    let mut pairs: Vec<(f64, u64)> = all.iter().map(|c| (c.theta, c.seed)).collect();
    pairs.dedup();
    pairs.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    pairs.dedup();
    let dev_dir = |theta: f64, seed: u64| {
        let s = dev_scene(&sw, &base, theta, seed);
        (cache.join(format!("dev_{}", hash_of(&s))), s)
    };
    if opts.plan {
        for &(th, seed) in &pairs {
            println!("develop {}", dev_dir(th, seed).0.display());
        }
        for c in &all {
            println!(
                "case {}",
                opts.out.join(format!("case_{}", c.tag())).display()
            );
        }
        return Ok(vec![]);
    }
    let mut jobs = vec![];
    for &(th, seed) in &pairs {
        let (dir, s) = dev_dir(th, seed);
        if let Some(j) = prepare(&s, &dir, None, format!("develop θ={th}° seed {seed}"))? {
            jobs.push(j);
        }
    }
    let mut failures = run_jobs(jobs, opts);
    if !failures.is_empty() {
        return Err(failures.join("\n"));
    }
    // 2. reference runs and cases, all from the developed states
    let mut jobs = vec![];
    let mut y0s: Vec<f64> = all.iter().map(|c| c.y0).collect();
    y0s.sort_by(f64::total_cmp);
    y0s.dedup();
    for &(th, seed) in &pairs {
        let (dev, _) = dev_dir(th, seed);
        for &y0 in &y0s {
            let s = ref_scene(&sw, &base, th, seed, y0);
            let dir = opts.out.join(format!("ref_th{th}_s{seed}_y{y0}"));
            if let Some(j) = prepare(
                &s,
                &dir,
                Some(dev.clone()),
                format!("reference θ={th}° seed {seed} y0={y0}"),
            )? {
                jobs.push(j);
            }
        }
    }
    for c in &all {
        let (dev, _) = dev_dir(c.theta, c.seed);
        let s = case_scene(&sw, &base, c);
        let dir = opts.out.join(format!("case_{}", c.tag()));
        if let Some(j) = prepare(&s, &dir, Some(dev), format!("case {}", c.tag()))? {
            jobs.push(j);
        }
    }
    failures.extend(run_jobs(jobs, opts));
    // 3. evaluate the finished cases
    let sigma = sw.vdv_sigma.unwrap_or(std::f64::consts::PI / 6.0);
    let mut results = vec![];
    for c in &all {
        let dir = opts.out.join(format!("case_{}", c.tag()));
        let refdir = opts
            .out
            .join(format!("ref_th{}_s{}_y{}", c.theta, c.seed, c.y0));
        if !finished(&dir, &case_scene(&sw, &base, c)) {
            continue;
        }
        match evaluate(&dir, Some(&refdir), sigma) {
            Ok(r) => {
                let _ = write_atomic(
                    &opts.out.join(format!("lift_{}.json", c.tag())),
                    serde_json::to_string_pretty(&r)
                        .unwrap_or_default()
                        .as_bytes(),
                );
                results.push(r);
            }
            Err(e) => failures.push(format!("evaluating {}: {e}", c.tag())),
        }
    }
    write_table(&opts.out, &sw, &results).map_err(|e| e.to_string())?;
    if let Err(e) = crate::app::plot::plot_sweep(&opts.out, &results) {
        failures.push(format!("plotting: {e}"));
    }
    if failures.is_empty() {
        Ok(results)
    } else {
        Err(failures.join("\n"))
    }
}
