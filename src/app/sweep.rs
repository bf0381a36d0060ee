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
use crate::lift::stats::Average;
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
    /// Site options of `--slurm` (partition, account, ...); the command line overrides them.
    #[serde(default)]
    pub slurm: Option<crate::app::slurm::site::Site>,
    /// Intruder lattices: every case is run with each (`IntruderLattice(nx, nz)`: nx·nz
    /// intruders at y0, see docs/statistics.md); default one intruder.
    #[serde(default = "one_intruder")]
    pub lattices: Vec<IntruderLattice>,
    /// Adaptive stop of every case: `UntilSe(se, check_every)` ends a case when its lift SE
    /// reaches `se` (checked at multiples of `check_every` steps, a multiple of the cases'
    /// tether cadence of 10 steps); `measure` is then the cap. See docs/statistics.md.
    #[serde(default)]
    pub until_se: Option<UntilSe>,
}

fn one_intruder() -> Vec<IntruderLattice> {
    vec![IntruderLattice { nx: 1, nz: 1 }]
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
    /// Intruders along x and z (1 × 1: one).
    pub lattice: (u32, u32),
}

impl Case {
    /// The case's name in folders and files; a lattice case ends in `_L{nx}x{nz}` (a single
    /// intruder's tag is as before lattices existed).
    pub fn tag(&self) -> String {
        let l = match self.lattice {
            (1, 1) => String::new(),
            (nx, nz) => format!("_L{nx}x{nz}"),
        };
        format!(
            "d{}_r{}_th{}_y{}_s{}{l}",
            self.d, self.rho, self.theta, self.y0, self.seed
        )
    }
}

/// Particle-steps per second and core that `--plan` converts to core-hours: the developed
/// chute25 flow on one core of this project's 2-core VMs (README, Performance).
pub const PLAN_RATE: f64 = 1.2e7;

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
    let sw = load_sweep_with(path, &[]).map_err(|e| format!("{:?}", miette::Report::new(e)))?;
    check_until_se(path, &sw)?;
    Ok(sw)
}

/// The adaptive stop of a sweep file: a positive SE target, checked at multiples of the
/// cases' tether cadence.
fn check_until_se(path: &Path, sw: &Sweep) -> Result<(), String> {
    if let Some(u) = &sw.until_se
        && (!(u.se.is_finite()
            && u.se > 0.0
            && u.min_t_over_tau.is_finite()
            && u.min_t_over_tau >= 0.0)
            || u.check_every == 0
            || !u.check_every.is_multiple_of(CASE_TETHER_EVERY))
    {
        return Err(format!(
            "{}: until_se: se must be a positive number (got {}), min_t_over_tau zero or positive (got {}) and check_every a positive multiple of {CASE_TETHER_EVERY} steps (got {})",
            path.display(),
            u.se,
            u.min_t_over_tau,
            u.check_every
        ));
    }
    Ok(())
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
pub fn load_inputs(
    path: &Path,
    sets: &[String],
    allow_large: bool,
) -> Result<(Sweep, Scene), SceneError> {
    let (sweep_sets, base_sets) = split_sets(sets);
    let sw = load_sweep_with(path, &sweep_sets)?;
    let base_path = path.parent().unwrap_or(Path::new(".")).join(&sw.base);
    let lo = load::LoadOptions {
        sets: base_sets,
        allow_large,
    };
    let (base, _, _) = load::load_with(&base_path, &lo)?;
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let p = load::patch(path, text, &sweep_sets)?;
    load::report(&p, sweep_check::check_scenes(&sw, &base))?;
    Ok((sw, base))
}

/// The tether cadence of every case [steps].
const CASE_TETHER_EVERY: u64 = 10;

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
                        for l in &sw.lattices {
                            v.push(Case {
                                d,
                                rho,
                                theta,
                                y0,
                                seed,
                                lattice: (l.nx, l.nz),
                            });
                        }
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
    s.output.contacts = None;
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
        w_scan: crate::probe::point::W_SCAN.to_vec(),
        reading: Default::default(),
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
        lattice: match c.lattice {
            (1, 1) => None,
            (nx, nz) => Some(IntruderLattice { nx, nz }),
        },
    });
    s.output.profiles.start = Some(t0);
    s.output.tether_every = CASE_TETHER_EVERY;
    s.time.until_se = sw.until_se.clone();
    s.probes.point = Some(PointProbe {
        every: sw.probe_every,
        reference_diameters: vec![],
        y: None,
        start: Some(t0),
        histogram_bin_pa: 50.0,
        w_scan: crate::probe::point::W_SCAN.to_vec(),
        reading: Default::default(),
    });
    s
}

/// Whether a run folder holds a finished run of `scene` (its `summary.json` records all
/// steps). No summary: not finished; a malformed one is an error (file, line, column), not
/// a reason to run the case again.
pub fn finished(dir: &Path, scene: &Scene) -> Result<bool, String> {
    let path = dir.join("summary.json");
    let Some(v) = crate::output::reader::read_json_if_present::<serde_json::Value>(&path)? else {
        return Ok(false);
    };
    let done = v["steps"].as_u64().ok_or_else(|| {
        format!(
            "{}: no field `steps` with a whole number of steps",
            path.display()
        )
    })?;
    let steps = (scene.time.duration / scene.time.dt).round() as u64;
    // a run its adaptive stop ended before the cap is complete too
    let stopped = scene.time.until_se.is_some()
        && v[crate::app::run::UNTIL_SE_STOP]["step"].as_u64() == Some(done);
    Ok(done == steps || stopped)
}

/// What a task of a sweep computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Kind {
    /// The developed flow of a (θ, seed), cached by its scene's hash.
    Flow,
    /// The reference run of a (θ, seed, y0).
    Reference,
    /// One intruder case.
    Case,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Flow => "flow",
            Kind::Reference => "ref",
            Kind::Case => "case",
        }
    }

    pub fn parse(s: &str) -> Option<Kind> {
        match s {
            "flow" => Some(Kind::Flow),
            "ref" => Some(Kind::Reference),
            "case" => Some(Kind::Case),
            _ => None,
        }
    }
}

/// One run of a sweep: its scene, its folder and the folder it starts from.
#[derive(Debug, Clone)]
pub struct Task {
    pub kind: Kind,
    /// Position among the tasks of its kind.
    pub index: usize,
    pub label: String,
    pub scene: Scene,
    pub dir: PathBuf,
    /// The developed flow it starts from (`None` for a flow).
    pub from: Option<PathBuf>,
    /// Index of its flow among the flows.
    pub flow: usize,
    /// For a case: index of the reference run of its (θ, seed, y0); for a reference, its own.
    pub group: usize,
}

impl Task {
    /// `kind:index`, the name a task has on the command line and in the SLURM ledger.
    pub fn id(&self) -> String {
        format!("{}:{}", self.kind.name(), self.index)
    }
}

/// Every run of a sweep, in the order the local sweep runs them.
#[derive(Debug, Clone)]
pub struct Plan {
    pub sweep: Sweep,
    pub base: Scene,
    pub out: PathBuf,
    pub cache: PathBuf,
    pub cases: Vec<Case>,
    pub flows: Vec<Task>,
    pub refs: Vec<Task>,
    /// The intruder cases, in the order of [`Plan::cases`].
    pub runs: Vec<Task>,
}

impl Plan {
    /// The plan of the sweep file `path` into `out` (developed flows in `cache`, default
    /// `<out>/../cache`).
    /// `sets` and `allow_large`: the `--set` overrides and `--allow-large` (see
    /// [`load_inputs`]); every task of the plan must be loaded with the same ones.
    pub fn load(
        path: &Path,
        out: &Path,
        cache: Option<&Path>,
        sets: &[String],
        allow_large: bool,
    ) -> Result<Plan, String> {
        let (sw, base) = load_inputs(path, sets, allow_large)
            .map_err(|e| format!("{:?}", miette::Report::new(e)))?;
        check_until_se(path, &sw)?;
        let cache = cache
            .map(Path::to_path_buf)
            .unwrap_or_else(|| out.parent().unwrap_or(Path::new(".")).join("cache"));
        let all = cases(&sw, &base);
        let mut pairs: Vec<(f64, u64)> = all.iter().map(|c| (c.theta, c.seed)).collect();
        pairs.dedup();
        pairs.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        pairs.dedup();
        let mut y0s: Vec<f64> = all.iter().map(|c| c.y0).collect();
        y0s.sort_by(f64::total_cmp);
        y0s.dedup();
        let flows: Vec<Task> = pairs
            .iter()
            .enumerate()
            .map(|(k, &(th, seed))| {
                let s = dev_scene(&sw, &base, th, seed);
                Task {
                    kind: Kind::Flow,
                    index: k,
                    label: format!("develop θ={th}° seed {seed}"),
                    dir: cache.join(format!("dev_{}", hash_of(&s))),
                    scene: s,
                    from: None,
                    flow: k,
                    group: 0,
                }
            })
            .collect();
        let flow_of = |th: f64, seed: u64| {
            pairs
                .iter()
                .position(|&p| p == (th, seed))
                .expect("every case's (θ, seed) is a flow")
        };
        let mut refs = vec![];
        for (f, &(th, seed)) in pairs.iter().enumerate() {
            for &y0 in &y0s {
                let k = refs.len();
                refs.push(Task {
                    kind: Kind::Reference,
                    index: k,
                    label: format!("reference θ={th}° seed {seed} y0={y0}"),
                    scene: ref_scene(&sw, &base, th, seed, y0),
                    dir: out.join(format!("ref_th{th}_s{seed}_y{y0}")),
                    from: Some(flows[f].dir.clone()),
                    flow: f,
                    group: k,
                });
            }
        }
        let runs = all
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let f = flow_of(c.theta, c.seed);
                let y = y0s.iter().position(|&y| y == c.y0).unwrap_or(0);
                Task {
                    kind: Kind::Case,
                    index: k,
                    label: format!("case {}", c.tag()),
                    scene: case_scene(&sw, &base, c),
                    dir: out.join(format!("case_{}", c.tag())),
                    from: Some(flows[f].dir.clone()),
                    flow: f,
                    group: f * y0s.len() + y,
                }
            })
            .collect();
        Ok(Plan {
            sweep: sw,
            base,
            out: out.to_path_buf(),
            cache,
            cases: all,
            flows,
            refs,
            runs,
        })
    }

    /// Particle-steps of the flows, the references and the cases (mobile particles × the
    /// steps each runs: a flow from t = 0, the others from the developed state).
    pub fn particle_steps(&self) -> [f64; 3] {
        let of = |ts: &[Task]| -> f64 {
            ts.iter()
                .map(|t| crate::app::sweep_plan::task_particle_steps(self, t))
                .sum()
        };
        [of(&self.flows), of(&self.refs), of(&self.runs)]
    }

    /// The tasks of one kind.
    pub fn tasks(&self, kind: Kind) -> &[Task] {
        match kind {
            Kind::Flow => &self.flows,
            Kind::Reference => &self.refs,
            Kind::Case => &self.runs,
        }
    }

    /// Every task: flows, references, cases.
    pub fn all(&self) -> impl Iterator<Item = &Task> {
        self.flows.iter().chain(&self.refs).chain(&self.runs)
    }

    /// The task named `kind:index`.
    pub fn task(&self, kind: Kind, index: usize) -> Result<&Task, String> {
        self.tasks(kind).get(index).ok_or_else(|| {
            format!(
                "this sweep has no {}:{index} (it has {} {} tasks, 0 to {})",
                kind.name(),
                self.tasks(kind).len(),
                kind.name(),
                self.tasks(kind).len().saturating_sub(1)
            )
        })
    }

    /// A digest of every task's folder and scene: two plans with the same identity run the
    /// same computations into the same folders.
    pub fn identity(&self) -> String {
        use sha2::{Digest, Sha256};
        let mut h = Sha256::new();
        for t in self.all() {
            h.update(t.id().as_bytes());
            h.update(t.dir.to_string_lossy().as_bytes());
            h.update(crate::output::checkpoint::scene_hash(&t.scene).as_bytes());
            h.update(t.scene.time.duration.to_le_bytes());
        }
        h.finalize()
            .iter()
            .take(8)
            .map(|b| format!("{b:02x}"))
            .collect()
    }
}

/// Write a task's `input.ron`; `None` when its folder already holds the finished run.
fn prepare(t: &Task) -> Result<Option<&Task>, String> {
    std::fs::create_dir_all(&t.dir)
        .map_err(|e| format!("cannot create {}: {e}", t.dir.display()))?;
    write_atomic(&t.dir.join("input.ron"), to_ron(&t.scene).as_bytes())
        .map_err(|e| e.to_string())?;
    if finished(&t.dir, &t.scene)? {
        return Ok(None);
    }
    Ok(Some(t))
}

/// Run tasks, `jobs` at a time, each as `granlift sweep SWEEP --run-task KIND:INDEX` (the
/// entry a SLURM batch task calls too, [`crate::app::sweep_task`]); returns the failures.
fn run_jobs(sweep: &Path, plan: &Plan, list: Vec<&Task>, opts: &SweepOptions) -> Vec<String> {
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("granlift"));
    let mut pending = list.into_iter();
    let mut running: Vec<(String, std::process::Child)> = vec![];
    let mut failures = vec![];
    loop {
        while running.len() < opts.jobs.max(1) {
            let Some(j) = pending.next() else { break };
            let mut cmd = Command::new(&exe);
            cmd.arg("sweep")
                .arg(sweep)
                .arg("--out")
                .arg(&plan.out)
                .arg("--cache")
                .arg(&plan.cache)
                .arg("--quiet")
                .arg("--threads")
                .arg(opts.threads.to_string())
                .arg("--run-task")
                .arg(j.id());
            if opts.allow_large {
                cmd.arg("--allow-large");
            }
            // the task re-reads the sweep: it gets the same overrides
            for a in &opts.sets {
                cmd.arg("--set").arg(a);
            }
            if !opts.quiet {
                eprintln!("sweep: start {}", j.label);
            }
            match cmd.stderr(std::process::Stdio::piped()).spawn() {
                Ok(c) => running.push((j.label.clone(), c)),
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

/// Columns of `sweep.csv`: the original ones, then the statistics of every number (see
/// docs/statistics.md).
pub const COLUMNS: &str = "d_over_dp,rho_i_over_rho_p,theta_deg,y0_m,seed,lift,lift_se,spring_over_weight,dp_over_p0,dt_over_t0,eq32_33,f_bn_over_weight,jing,vdv_b130,vdv_b93,archimedes,phi,phi_i,i_theta,mu_bulk,neutral_rho_i_over_rho_p,window_start_s,window_end_s,averaging_s,flow_steady,\
lift_avg_s,lift_tau_s,lift_t_over_tau,lift_resolved,spring_over_weight_se,\
p1_pa,p1_pa_se,p1_pa_avg_s,p1_pa_tau_s,t1_j,t1_j_se,t1_j_avg_s,t1_j_tau_s,\
p0_pa,p0_pa_se,p0_pa_avg_s,p0_pa_tau_s,t0_j,t0_j_se,t0_j_avg_s,t0_j_tau_s,\
dp_over_p0_se,dp_over_p0_avg_s,dp_over_p0_resolved,dt_over_t0_se,dt_over_t0_avg_s,dt_over_t0_resolved,\
eq32_33_se,eq32_33_avg_s,eq32_33_resolved,f_bn_over_weight_se,f_bn_over_weight_avg_s,f_bn_over_weight_resolved,\
neutral_rho_i_over_rho_p_se,neutral_rho_i_over_rho_p_avg_s,\
jing_se,vdv_b130_se,vdv_b93_se,archimedes_se,\
intruders,min_gap_over_dp,gap_valid";

fn csv_row(r: &LiftResult) -> String {
    let o = |v: Option<f64>| v.map(|x| format!("{x:.6e}")).unwrap_or_default();
    let mut row = format!(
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
    );
    row += &format!(
        ",{:.4},{:.6e},{:.1},{},{:.6e}",
        r.lift_avg_s, r.lift_tau_s, r.lift_t_over_tau, r.lift_resolved, r.lift_se
    );
    // a measured average: value, SE, averaging time, τ
    let m = |a: Option<Average>| match a {
        Some(a) => format!(
            ",{:.6e},{:.6e},{:.4},{:.6e}",
            a.mean, a.se, a.avg_s, a.tau_s
        ),
        None => ",,,,".into(),
    };
    for a in [r.p1, r.t1, r.p0, r.t0] {
        row += &m(a);
    }
    // a derived number: SE, averaging time (of its least resolved input), resolved
    let d = |a: Option<Average>, flag: bool| match a {
        Some(a) if flag => format!(",{:.6e},{:.4},{}", a.se, a.avg_s, a.resolved),
        Some(a) => format!(",{:.6e},{:.4}", a.se, a.avg_s),
        None if flag => ",,,".into(),
        None => ",,".into(),
    };
    for a in [r.dp_over_p0_avg, r.dt_over_t0_avg, r.eq33_avg, r.f_bn_avg] {
        row += &d(a, true);
    }
    row += &d(r.neutral_avg, false);
    // Jing, van der Vaart and Archimedes use φ, φ_I, I_θ, μ only, which carry no SE
    row += ",,,,";
    // the intruder lattice: its size, smallest surface gap over d_p, validity
    let n = r.lattice.map_or(1, |[nx, nz]| nx * nz);
    row += &format!(
        ",{n},{},{}",
        r.min_gap_over_dp
            .map(|g| format!("{g:.4}"))
            .unwrap_or_default(),
        r.gap_valid.map(|v| v.to_string()).unwrap_or_default()
    );
    row
}

/// Columns of `sweep_seeds.csv`.
pub const SEED_COLUMNS: &str = "d_over_dp,rho_i_over_rho_p,theta_deg,y0_m,seeds,lift,lift_se,lift_chi2,lift_dof,lift_p_value,dp_over_p0,dp_over_p0_se,dp_over_p0_chi2,dp_over_p0_p_value,dt_over_t0,dt_over_t0_se,dt_over_t0_chi2,dt_over_t0_p_value,lift_avg_s_total,all_resolved";

/// The seeds of each (θ, y0, ρ_I/ρ_p, d_I/d_p) combined: weighted means, SEs and the
/// chi-square check of their scatter ([`crate::lift::seeds::combine`]).
pub fn seed_table(rs: &[&LiftResult]) -> String {
    use crate::lift::seeds::combine;
    let mut s = String::from(SEED_COLUMNS);
    s += "\n";
    let key = |r: &LiftResult| {
        (
            r.theta_deg,
            r.y0_m,
            r.rho_i_over_rho_p,
            r.d_over_dp,
            r.lattice.map_or(1, |[nx, nz]| nx * nz),
        )
    };
    let mut k = 0;
    while k < rs.len() {
        let group: Vec<&LiftResult> = rs[k..]
            .iter()
            .take_while(|r| key(r) == key(rs[k]))
            .copied()
            .collect();
        k += group.len();
        let g0 = group[0];
        let c = |f: &dyn Fn(&LiftResult) -> Option<(f64, f64)>| {
            let xs: Option<Vec<(f64, f64)>> = group.iter().map(|r| f(r)).collect();
            xs.and_then(|x| combine(&x))
        };
        let lift = c(&|r| Some((r.lift, r.lift_se)));
        let dp = c(&|r| Some((r.dp_over_p0?, r.dp_over_p0_avg?.se)));
        let dt = c(&|r| Some((r.dt_over_t0?, r.dt_over_t0_avg?.se)));
        let e = |v: Option<crate::lift::seeds::Combined>, dof: bool| match v {
            Some(c) if dof => format!(
                ",{:.6e},{:.6e},{:.4},{},{:.4}",
                c.mean, c.se, c.chi2, c.dof, c.p_value
            ),
            Some(c) => format!(
                ",{:.6e},{:.6e},{:.4},{:.4}",
                c.mean, c.se, c.chi2, c.p_value
            ),
            None if dof => ",,,,,".into(),
            None => ",,,,".into(),
        };
        s += &format!(
            "{},{},{},{},{}",
            g0.d_over_dp,
            g0.rho_i_over_rho_p,
            g0.theta_deg,
            g0.y0_m,
            group.len()
        );
        s += &e(lift, true);
        s += &e(dp, false);
        s += &e(dt, false);
        s += &format!(
            ",{:.4},{}\n",
            group.iter().map(|r| r.lift_avg_s).sum::<f64>(),
            group.iter().all(|r| r.lift_resolved)
        );
    }
    s
}

/// Write `sweep.csv` from the results (sorted by the case parameters).
/// `threads`: the threads of each case's run (the header's provenance).
pub fn write_table(
    out: &Path,
    sw: &Sweep,
    results: &[LiftResult],
    threads: usize,
) -> std::io::Result<()> {
    let mut s = format!(
        "# granlift {} sweep {}: one row per case; forces normalised by m_I g_y\n",
        env!("CARGO_PKG_VERSION"),
        sw.name
    );
    s += &format!(
        "# {} (per case)\n",
        crate::output::provenance::Provenance::with_threads(threads).header_line_with_threads()
    );
    s += "# lift = F_lift/(m_I g_y) = 1 - <F_s,y>/(m_I g_y), lift_se its standard error s sqrt(2 tau/N) with tau the integrated autocorrelation time; spring_over_weight = -<F_s,y>/(m_I g_y) (paper's F_s, Fig. 6)\n";
    s += "# <x>_se: standard error; <x>_avg_s: averaging time [s] (derived numbers: of their least resolved input); <x>_tau_s: integrated autocorrelation time [s]; lift_t_over_tau = T/tau; <x>_resolved: T/tau >= 50 and the block-averaging cross-check agrees (docs/statistics.md)\n";
    s += "# p1_pa, t1_j: the intruder run's probe P [Pa] and T [J] over the window; p0_pa, t0_j: the reference run's at the same place; SEs of dp_over_p0, dt_over_t0, eq32_33, f_bn_over_weight, neutral_rho_i_over_rho_p by the delta method (P1, T1 through their joint series); jing_se, vdv_*_se, archimedes_se are empty (phi, phi_I, I_theta, mu carry no SE)\n";
    s += "# dp_over_p0, dt_over_t0: intruder run minus reference run at the intruder position; eq32_33 = (2 - exp(-dT/T0 + dP/P0)) rho_p/rho_I\n";
    s += &format!(
        "# jing: Eq. (7) times phi; vdv_*: van der Vaart Eq. (5)-(6) with phi_I from the radical Voronoi cell, Saffman scale Sigma = {:.6} (S = Sigma rho_p g_y d_p^2)\n",
        sw.vdv_sigma.unwrap_or(std::f64::consts::PI / 6.0)
    );
    s += COLUMNS;
    s += "\n";
    let mut rs: Vec<&LiftResult> = results.iter().collect();
    rs.sort_by(|a, b| {
        let n = |r: &LiftResult| r.lattice.map_or(1, |[nx, nz]| nx * nz);
        (
            a.theta_deg,
            a.y0_m,
            a.rho_i_over_rho_p,
            a.d_over_dp,
            n(a),
            a.seed,
        )
            .partial_cmp(&(
                b.theta_deg,
                b.y0_m,
                b.rho_i_over_rho_p,
                b.d_over_dp,
                n(b),
                b.seed,
            ))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    for r in &rs {
        s += &csv_row(r);
        s += "\n";
    }
    let (pts, fit) = crate::lift::experiment::fit_a_over(rs.iter().copied());
    if let Some((a, se)) = fit {
        s += &format!(
            "# Eq. (29) York errors-in-variables fit through the origin over the {} cases: F_s = F_bn / a, a = {a:.4} +- {se:.4} (paper: 0.55 +- 0.035)\n",
            pts.len()
        );
    }
    write_atomic(&out.join("sweep.csv"), s.as_bytes())?;
    let mut t = format!(
        "# granlift {} sweep {}: the seeds of each case combined\n",
        env!("CARGO_PKG_VERSION"),
        sw.name
    );
    t += "# <x>: inverse-variance weighted mean over the seeds, <x>_se = 1/sqrt(sum 1/se_i^2); <x>_chi2 = sum ((x_i - mean)/se_i)^2 with lift_dof = seeds - 1 degrees of freedom, <x>_p_value = P(chi2_dof >= chi2) (small: the quoted SEs understate the seeds' scatter; 1 with one seed)\n";
    t += "# lift_avg_s_total: the seeds' averaging times added [s]; all_resolved: every seed's lift average resolved (T/tau >= 50)\n";
    t += &seed_table(&rs);
    write_atomic(&out.join("sweep_seeds.csv"), t.as_bytes())
}

/// Run (or continue) a sweep.
pub fn run_sweep(path: &Path, opts: &SweepOptions) -> Result<Vec<LiftResult>, String> {
    let plan = Plan::load(
        path,
        &opts.out,
        opts.cache.as_deref(),
        &opts.sets,
        opts.allow_large,
    )?;
    std::fs::create_dir_all(&opts.out).map_err(|e| e.to_string())?;
    if opts.plan {
        print!("{}", crate::app::sweep_plan::plan_text(&plan));
        return Ok(vec![]);
    }
    // 1. developed states, cached by scene hash
    let mut jobs = vec![];
    for t in &plan.flows {
        jobs.extend(prepare(t)?);
    }
    let mut failures = run_jobs(path, &plan, jobs, opts);
    if !failures.is_empty() {
        return Err(failures.join("\n"));
    }
    // 2. reference runs and cases, all from the developed states
    let mut jobs = vec![];
    for t in plan.refs.iter().chain(&plan.runs) {
        jobs.extend(prepare(t)?);
    }
    failures.extend(run_jobs(path, &plan, jobs, opts));
    // 3. evaluate the finished cases
    let (results, _missing) = collect(&plan, opts.threads, &mut failures)?;
    if failures.is_empty() {
        Ok(results)
    } else {
        Err(failures.join("\n"))
    }
}

/// Evaluate the finished cases of a sweep: `lift_<case>.json`, `sweep.csv` and the figures.
/// Returns the results and the cases without a result (not finished, or their evaluation
/// failed, which is added to `failures`).
pub fn collect(
    plan: &Plan,
    threads: usize,
    failures: &mut Vec<String>,
) -> Result<(Vec<LiftResult>, Vec<String>), String> {
    let sw = &plan.sweep;
    let sigma = sw.vdv_sigma.unwrap_or(std::f64::consts::PI / 6.0);
    let mut results = vec![];
    let mut missing = vec![];
    for (c, t) in plan.cases.iter().zip(&plan.runs) {
        let refdir = &plan.refs[t.group].dir;
        match finished(&t.dir, &t.scene) {
            Ok(true) => {}
            Ok(false) => {
                missing.push(format!("{} {} (not finished)", t.id(), t.dir.display()));
                continue;
            }
            Err(e) => {
                missing.push(format!(
                    "{} {} (unreadable summary)",
                    t.id(),
                    t.dir.display()
                ));
                failures.push(format!("collecting {}: {e}", c.tag()));
                continue;
            }
        }
        match evaluate(&t.dir, Some(refdir), sigma) {
            Ok(r) => {
                let _ = write_atomic(
                    &plan.out.join(format!("lift_{}.json", c.tag())),
                    serde_json::to_string_pretty(&r)
                        .unwrap_or_default()
                        .as_bytes(),
                );
                results.push(r);
            }
            Err(e) => {
                missing.push(format!(
                    "{} {} (evaluation failed)",
                    t.id(),
                    t.dir.display()
                ));
                failures.push(format!("evaluating {}: {e}", c.tag()));
            }
        }
    }
    write_table(&plan.out, sw, &results, threads).map_err(|e| e.to_string())?;
    if let Err(e) = crate::app::plot::plot_sweep(&plan.out, &results) {
        failures.push(format!("plotting: {e}"));
    }
    Ok((results, missing))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sweep's collection reads a case's summary.json strictly: no file is an unfinished
    /// case, a malformed one is an error with file, line and column (not a case to rerun).
    #[test]
    fn a_malformed_summary_is_an_error_not_an_unfinished_case() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let s = match load::load(&root.join("scenes/quick.ron")) {
            Ok((s, _, _)) => s,
            Err(e) => panic!("{}", e.message),
        };
        let d = std::env::temp_dir().join(format!("granlift-finished-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        assert_eq!(finished(&d, &s), Ok(false));
        let steps = (s.time.duration / s.time.dt).round() as u64;
        let p = d.join("summary.json");
        std::fs::write(&p, format!("{{\"steps\": {steps}}}")).unwrap();
        assert_eq!(finished(&d, &s), Ok(true));
        std::fs::write(&p, "{\"steps\": 5}").unwrap();
        assert_eq!(finished(&d, &s), Ok(false));
        std::fs::write(&p, "{\n\"steps\": }").unwrap();
        let e = finished(&d, &s).unwrap_err();
        assert!(e.contains("summary.json:2:"), "{e}");
        std::fs::write(&p, "{\"step\": 5}").unwrap();
        let e = finished(&d, &s).unwrap_err();
        assert!(e.contains("no field `steps`"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[cfg(test)]
mod stats_columns {
    use super::*;

    fn result(d: f64, seed: u64, lift: f64, se: f64) -> LiftResult {
        let a = Average {
            mean: 0.1,
            se: 0.01,
            avg_s: 5.0,
            tau_s: 0.05,
            t_over_tau: 100.0,
            tau_block_s: None,
            resolved: true,
            samples: 500,
        };
        LiftResult {
            d_over_dp: d,
            seed,
            lift,
            lift_se: se,
            lift_avg_s: 5.0,
            lift_resolved: true,
            dp_over_p0: Some(0.1),
            dp_over_p0_avg: Some(a),
            p1: Some(a),
            neutral_avg: Some(a),
            ..Default::default()
        }
    }

    /// `lattices` is a case dimension: a 1 × 1 case keeps the single intruder's tag and scene
    /// (and so its folder and hash), a 2 × 2 one gets `_L2x2` and the lattice.
    #[test]
    fn a_sweep_runs_each_case_with_each_lattice() {
        let dir = std::env::temp_dir().join(format!("granlift-sweep-lat-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("l.ron");
        std::fs::write(&p, "Sweep(name: \"l\", base: \"b.ron\", d_over_dp: [2.0], develop: 1.0, equilibrate: 0.1, measure: 5.0, reference_measure: 1.0, lattices: [IntruderLattice(nx: 1, nz: 1), IntruderLattice(nx: 2, nz: 2)])").unwrap();
        let sw = load_sweep(&p).unwrap();
        let (base, _, _) =
            load::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/quick.ron")).unwrap();
        let cs = cases(&sw, &base);
        assert_eq!(cs.len(), 2);
        assert_eq!(cs[0].tag(), "d2_r1_th25_y0.1_s1");
        assert_eq!(cs[1].tag(), "d2_r1_th25_y0.1_s1_L2x2");
        let single = case_scene(&sw, &base, &cs[0]);
        assert_eq!(single.intruder.as_ref().unwrap().lattice, None);
        assert!(
            !to_ron(&single).contains("lattice"),
            "the single case's scene is unchanged"
        );
        assert_eq!(
            case_scene(&sw, &base, &cs[1]).intruder.unwrap().lattice,
            Some(IntruderLattice { nx: 2, nz: 2 })
        );
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_sweep_passes_its_adaptive_stop_to_the_cases() {
        let dir = std::env::temp_dir().join(format!("granlift-sweep-until-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let write = |name: &str, extra: &str| {
            let p = dir.join(name);
            let text = format!(
                "Sweep(name: \"u\", base: \"b.ron\", d_over_dp: [2.0], develop: 1.0, equilibrate: 0.1, measure: 5.0, reference_measure: 1.0{extra})"
            );
            std::fs::write(&p, text).unwrap();
            p
        };
        let sw = load_sweep(&write(
            "ok.ron",
            ", until_se: UntilSe(se: 0.05, check_every: 5000)",
        ))
        .unwrap();
        assert_eq!(sw.until_se.as_ref().map(|u| u.se), Some(0.05));
        let (base, _, _) =
            load::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/quick.ron")).unwrap();
        let c = &cases(&sw, &base)[0];
        assert_eq!(case_scene(&sw, &base, c).time.until_se, sw.until_se);
        let e = load_sweep(&write(
            "bad.ron",
            ", until_se: UntilSe(se: 0.05, check_every: 15)",
        ))
        .unwrap_err();
        assert!(e.contains("bad.ron") && e.contains("multiple of 10"), "{e}");
        let e = load_sweep(&write("neg.ron", ", until_se: UntilSe(se: -1.0)")).unwrap_err();
        assert!(e.contains("positive number"), "{e}");
        let e = load_sweep(&write(
            "tau.ron",
            ", until_se: UntilSe(se: 0.05, min_t_over_tau: -3.0)",
        ))
        .unwrap_err();
        assert!(e.contains("min_t_over_tau zero or positive"), "{e}");
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn every_row_has_every_column() {
        let n = COLUMNS.split(',').count();
        for r in [result(2.0, 1, 1.0, 0.1), LiftResult::default()] {
            assert_eq!(csv_row(&r).split(',').count(), n);
        }
        let names: Vec<&str> = COLUMNS.split(',').collect();
        let mut dedup = names.clone();
        dedup.sort();
        dedup.dedup();
        assert_eq!(dedup.len(), names.len(), "column names are unique");
    }

    #[test]
    fn seeds_are_combined_per_case() {
        // two seeds at d = 2 (1.0 ± 0.1 and 1.4 ± 0.1: mean 1.2, SE 0.1/sqrt 2, χ² = 8),
        // one at d = 4
        let rs = [
            result(2.0, 1, 1.0, 0.1),
            result(2.0, 2, 1.4, 0.1),
            result(4.0, 1, 0.9, 0.05),
        ];
        let refs: Vec<&LiftResult> = rs.iter().collect();
        let t = seed_table(&refs);
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 3);
        let head: Vec<&str> = lines[0].split(',').collect();
        let row: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(row.len(), head.len());
        let f = |n: &str| {
            row[head.iter().position(|h| *h == n).unwrap()]
                .parse::<f64>()
                .unwrap()
        };
        assert_eq!(f("seeds"), 2.0);
        // printed to 7 significant digits: ±1e-6
        assert!((f("lift") - 1.2).abs() < 1e-6);
        assert!((f("lift_se") - 0.1 / 2f64.sqrt()).abs() < 1e-6);
        assert!((f("lift_chi2") - 8.0).abs() < 1e-6);
        // P(χ²_1 ≥ 8) = erfc(2) = 0.004678
        assert!((f("lift_p_value") - 0.0047).abs() < 1e-4);
        assert!(lines[2].starts_with("4,"));
    }
}
