//! `granlift run`: step a scene to its duration, writing the outputs at their cadences,
//! checkpoints at a wall-clock cadence, at SIGINT and at the end.

use crate::output::atomic::write_atomic;
use crate::output::checkpoint::{self, CheckpointMeta, scene_hash};
use crate::output::csv::CsvStream;
use crate::output::progress::Progress;
use crate::output::provenance::Provenance;
use crate::output::run_folder;
use crate::output::summary::{Summary, TetherSummary};
use crate::probe::cg_profiles::{Bagnold, CgProfiles};
use crate::probe::slab::{SlabAccumulator, SlabRow, surface_and_bulk};
use crate::scene::schema::Scene;
use crate::scene::to_ron;
use crate::sim::Sim;
use crate::systems::watchdog;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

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
    Checkpoint(#[from] checkpoint::CheckpointError),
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

/// The end-of-run line's list rebuilds: those of this run (a run started `--from` or
/// resumed carries the earlier ones in its total, which `summary.json` reports).
fn rebuild_line(session: u64, steps: u64, total: u64) -> String {
    let every = if session > 0 {
        format!(", one every {:.0} steps", steps as f64 / session as f64)
    } else {
        String::new()
    };
    if total > session {
        format!("{session} list rebuilds in this run{every} ({total} since t = 0)")
    } else {
        format!("{session} list rebuilds{every}")
    }
}

fn io<E: std::fmt::Display>(what: &str) -> impl FnOnce(E) -> RunError + '_ {
    move |e| RunError::Io(format!("{what}: {e}"))
}

/// Accumulators that a checkpoint must carry so that a resumed run reports the same figures.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct Observers {
    pub slab: Option<SlabAccumulator>,
    pub settled: Option<(f64, f64)>,
    pub max_overlap: f64,
    /// Σ F_s,y and count over the averaging window.
    pub spring_sum: f64,
    pub spring_n: u64,
    pub spring_t: [f64; 2],
    /// Wall time of earlier sessions [s].
    pub wall_before: f64,
    /// Coarse-graining probes.
    pub probes: crate::app::probes::ProbeSet,
    /// Steps at which VTK frames were written.
    pub frame_steps: Vec<u64>,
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

struct Streams {
    thermo: CsvStream,
    tether: Option<CsvStream>,
    dump: Option<CsvStream>,
    /// `contacts.dump` (`output.contacts`).
    contacts: Option<CsvStream>,
}

impl Streams {
    fn lengths(&mut self) -> std::io::Result<BTreeMap<String, u64>> {
        let mut m = BTreeMap::new();
        m.insert("thermo.csv".into(), self.thermo.sync()?);
        if let Some(t) = self.tether.as_mut() {
            m.insert("tether.csv".into(), t.sync()?);
        }
        if let Some(t) = self.dump.as_mut() {
            m.insert("dump.lammpstrj".into(), t.sync()?);
        }
        if let Some(t) = self.contacts.as_mut() {
            m.insert("contacts.dump".into(), t.sync()?);
        }
        Ok(m)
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

fn header_comments(scene: &Scene, sim: &Sim, what: &str, columns: &[(&str, &str)]) -> Vec<String> {
    let mut c = vec![
        format!("granlift {} {what}", env!("CARGO_PKG_VERSION")),
        Provenance::current().header_line(),
        format!(
            "scene {} seed {} dt {:e} s theta {} deg",
            scene.name, scene.seed, sim.model.dt, scene.gravity.theta_deg
        ),
    ];
    for (k, v) in columns {
        c.push(format!("{k}: {v}"));
    }
    c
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

/// Write `profiles.csv` (atomically).
pub fn write_profiles(
    dir: &Path,
    scene: &Scene,
    sim: &Sim,
    slab: &SlabAccumulator,
    cg: Option<&CgProfiles>,
) -> std::io::Result<()> {
    let rows = slab.rows(sim.model.lx * sim.model.lz);
    let cg_rows = cg.map(|c| c.rows(sim.model.d_ref, sim.model.rho_ref));
    let mut s = String::new();
    s += &format!(
        "# granlift {} profiles along y\n",
        env!("CARGO_PKG_VERSION")
    );
    s += &format!("# {}\n", Provenance::current().header_line());
    s += &format!(
        "# scene {} seed {} theta {} deg\n",
        scene.name, scene.seed, scene.gravity.theta_deg
    );
    s += &format!(
        "# slabs: width {} m, {} samples every {} steps, window t = {:.4} .. {:.4} s\n",
        slab.bin, slab.samples, scene.output.profiles.every, slab.t_first, slab.t_last
    );
    s += "# y_m: slab centre; phi: solid fraction (exact sphere-slab volumes); ux_m_s: volume-weighted mean u_x;\n";
    s += "# weight_above_pa: weight of the material above y per unit area, |g_y| sum(m above)/(lx lz)\n";
    let mut head = String::from("y_m,phi,ux_m_s,weight_above_pa");
    if let Some(c) = cg {
        s += &format!(
            "# coarse graining (Eq. 10-11, Heaviside sphere): w = {} m, {} x {} centres per height, {} samples, window t = {:.4} .. {:.4} s\n",
            c.w, c.centres, c.centres, c.samples, c.t_first, c.t_last
        );
        s += "# cg_p_pa = tr(sigma)/3 (compression positive), cg_sxx/syy/szz/sxy_pa stress components (contact + kinetic) [Pa],\n";
        s += "# cg_t_j granular temperature Eq. (11) [J], cg_phi solid fraction (lens volumes), cg_ux_m_s mean u_x,\n";
        s += "# gamma_dot_per_s = d cg_ux/dy, inertial = gamma_dot d_p / sqrt(P/rho_p), mu_bulk = |sxy|/P\n";
        head += ",cg_p_pa,cg_sxx_pa,cg_syy_pa,cg_szz_pa,cg_sxy_pa,cg_t_j,cg_phi,cg_ux_m_s,gamma_dot_per_s,inertial,mu_bulk";
    }
    s += &head;
    s += "\n";
    for (k, r) in rows.iter().enumerate() {
        s += &format!(
            "{:.6e},{:.6e},{:.6e},{:.6e}",
            r.y, r.phi, r.ux, r.weight_above
        );
        if let Some(c) = cg_rows.as_ref().and_then(|v| v.get(k)) {
            s += &format!(
                ",{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                c.p,
                c.sxx,
                c.syy,
                c.szz,
                c.sxy,
                c.temperature,
                c.phi,
                c.ux,
                c.gamma_dot,
                c.inertial,
                c.mu
            );
        }
        s += "\n";
    }
    write_atomic(&dir.join("profiles.csv"), s.as_bytes())
}

/// The instantaneous slab profile of the current state.
fn instant_profile(sim: &Sim, floor: f64, bin: f64) -> Vec<SlabRow> {
    let mut acc = SlabAccumulator::for_state(bin, &sim.state, floor);
    acc.sample(
        &sim.state,
        &sim.model,
        sim.time(),
        sim.model.gravity_at(sim.state.step).y,
    );
    acc.rows(sim.model.lx * sim.model.lz)
}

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
}

impl Runner<'_> {
    fn checkpoint(&mut self, wall_session: f64) -> Result<(), RunError> {
        let streams = self.streams.lengths().map_err(io("syncing outputs"))?;
        let history = self.sim.lists.export_history(&self.sim.state);
        let c = self.sim.lists.criterion_state();
        let mut obs = self.obs.clone();
        obs.wall_before += wall_session;
        let meta = CheckpointMeta {
            version: checkpoint::VERSION,
            scene_hash: scene_hash(&self.scene),
            step: self.sim.state.step,
            n: self.sim.state.n(),
            n_small: self.sim.state.n_small,
            n_glued: self.sim.state.glued.len(),
            n_history: history.len(),
            rebuilds: self.sim.lists.rebuilds,
            last_build_step: self.sim.lists.last_build_step,
            common: [c.x, c.y, c.z],
            advect: self.sim.lists.advect.clone(),
            spring_force: self.sim.spring_force,
            streams,
            observers: serde_json::to_value(&obs).unwrap_or_default(),
            wall_s: obs.wall_before,
            image: Vec::new(),
        };
        let bytes = checkpoint::encode(&meta, &self.sim.state, &history);
        write_atomic(&self.opts.out.join("checkpoint.bin"), &bytes)
            .map_err(io("writing checkpoint"))?;
        self.write_observations()
    }

    /// Profiles and probe files, from the accumulators as they are now.
    fn write_observations(&self) -> Result<(), RunError> {
        if let Some(slab) = &self.obs.slab {
            write_profiles(
                &self.opts.out,
                &self.scene,
                &self.sim,
                slab,
                self.obs.probes.cg.as_ref(),
            )
            .map_err(io("writing profiles.csv"))?;
        }
        let bin = self
            .scene
            .probes
            .point
            .as_ref()
            .map(|p| p.histogram_bin_pa)
            .unwrap_or(50.0);
        self.obs
            .probes
            .write(&self.opts.out, &self.scene, bin)
            .map_err(io("writing probe files"))?;
        Ok(())
    }

    /// The slab grid (created at the first profile or probe sample, fixed afterwards).
    fn ensure_slab(&mut self) {
        if self.obs.slab.is_none() {
            self.obs.slab = Some(SlabAccumulator::for_state(
                self.bin,
                &self.sim.state,
                self.floor,
            ));
        }
    }

    /// Whether anything reads the state at the end of step `step` (then that step must
    /// leave a synchronous state, see [`crate::schedule`]). Must cover every branch of
    /// [`Runner::observe`] that reads positions, velocities or forces.
    fn observes(&self, step: u64, total: u64) -> bool {
        let sc = &self.scene.output;
        let settle = self.sim.model.settle_steps;
        step == total
            || step.is_multiple_of(sc.thermo_every)
            || (step >= self.profile_start && step.is_multiple_of(sc.profiles.every))
            || sc
                .frames
                .as_ref()
                .is_some_and(|f| step.is_multiple_of(f.every))
            || self.pcfg.due(step)
            || contacts_due(&self.scene, step)
            || (settle > 0 && step == settle)
    }

    fn observe(&mut self, diag: bool) -> Result<(), RunError> {
        let step = self.sim.state.step;
        let out = self.scene.output.clone();
        let sc = &out;
        if diag {
            let (ov, _) = self.sim.forces.max_overlap();
            self.obs.max_overlap = self.obs.max_overlap.max(ov);
        }
        if step.is_multiple_of(sc.thermo_every) {
            let row = thermo_row(&self.sim);
            self.streams
                .thermo
                .row(&row)
                .map_err(io("writing thermo.csv"))?;
        }
        if let Some(t) = self.streams.tether.as_mut()
            && step.is_multiple_of(sc.tether_every)
            && self.sim.intruder_slot().is_some()
        {
            // the height the spring force was computed at (x may already be drifted)
            if self.sim.tethers.len() == 1 {
                let y = self.sim.tether_y;
                t.row(&[
                    format!("{:.10e}", self.sim.time()),
                    format!("{y:e}"),
                    format!("{:e}", self.sim.spring_force),
                ])
                .map_err(io("writing tether.csv"))?;
            } else {
                t.row(&lattice_tether_row(&self.sim))
                    .map_err(io("writing tether.csv"))?;
            }
        }
        if step >= self.profile_start {
            if !self.sim.tethers.is_empty() {
                if self.obs.spring_n == 0 {
                    self.obs.spring_t[0] = self.sim.time();
                }
                self.obs.spring_sum += if self.sim.tethers.len() == 1 {
                    self.sim.spring_force
                } else {
                    // a lattice: the mean over its intruders
                    let e = &self.sim.tether_each;
                    e.iter().map(|p| p.0).sum::<f64>() / e.len().max(1) as f64
                };
                self.obs.spring_n += 1;
                self.obs.spring_t[1] = self.sim.time();
            }
            if step.is_multiple_of(sc.profiles.every) {
                let gy = self.sim.model.gravity_at(step).y;
                self.ensure_slab();
                let t = self.sim.time();
                if let Some(s) = self.obs.slab.as_mut() {
                    s.sample(&self.sim.state, &self.sim.model, t, gy);
                }
            }
        }
        if let Some(fr) = sc.frames.clone()
            && step.is_multiple_of(fr.every)
        {
            self.sim.sync_world();
            if fr.vtk {
                self.obs.frame_steps.retain(|&k| k < step);
                self.obs.frame_steps.push(step);
                crate::output::frames::write_vtu(&self.opts.out, &self.sim, &self.obs.frame_steps)
                    .map_err(io("writing a VTK frame"))?;
            }
            if let Some(d) = self.streams.dump.as_mut() {
                let mut buf = Vec::new();
                crate::output::frames::append_dump(&mut buf, &self.sim)
                    .map_err(io("writing the dump"))?;
                d.text(&String::from_utf8_lossy(&buf))
                    .map_err(io("writing the dump"))?;
            }
        }
        if let Some(c) = self.streams.contacts.as_mut()
            && contacts_due(&self.scene, step)
        {
            c.text(&crate::output::contacts::frame(&self.sim))
                .map_err(io("writing contacts.dump"))?;
        }
        if self.pcfg.due(step) {
            let t0 = Instant::now();
            self.ensure_slab();
            self.obs
                .probes
                .observe(&self.pcfg, &self.scene, &self.sim, self.obs.slab.as_ref());
            self.sim.timers.add("probes", t0.elapsed());
        }
        let settle = self.sim.model.settle_steps;
        if settle > 0 && step == settle {
            let rows = instant_profile(&self.sim, self.floor, self.bin);
            self.obs.settled = surface_and_bulk(
                &rows,
                base_floor(&self.scene, &self.sim),
                self.sim.model.d_ref,
            );
        }
        Ok(())
    }

    fn summary(&self, session_wall: f64, session_steps: u64) -> Summary {
        let sim = &self.sim;
        let st = &sim.state;
        let n = st.n();
        let prof = self
            .obs
            .slab
            .as_ref()
            .map(|s| s.rows(sim.model.lx * sim.model.lz));
        let hb = prof
            .as_ref()
            .and_then(|r| surface_and_bulk(r, base_floor(&self.scene, sim), sim.model.d_ref));
        let mut timing = BTreeMap::new();
        for (k, v) in sim.timers.pairs(session_wall) {
            timing.insert(k, v);
        }
        let tether = sim.tethers.first().map(|t| {
            let sp = &sim.model.species[sim.model.intruder_species.unwrap_or(0)];
            let gy = sim.model.gravity.y.abs();
            let weight = sp.mass * gy;
            let mean = if self.obs.spring_n > 0 {
                self.obs.spring_sum / self.obs.spring_n as f64
            } else {
                0.0
            };
            TetherSummary {
                k_s_n_per_m: t.k_s,
                y0_m: t.y0,
                mean_spring_force_n: mean,
                weight_n: weight,
                // F_lift = −(F_s + F_g) along y: F_g = −m g_y, so F_lift = m|g_y| − F_s
                lift_over_weight: (weight - mean) / weight,
                samples: self.obs.spring_n,
                window_s: self.obs.spring_t,
            }
        });
        // every mobile particle but the intruder (bed and explicit particles alike)
        let n_bed = n - sim.tethers.len();
        let extra = self.cg_summary(hb);
        Summary {
            granlift_version: env!("CARGO_PKG_VERSION").into(),
            provenance: Provenance::current(),
            scene: self.scene.name.clone(),
            particles: n_bed,
            mobile_particles: n,
            glued_particles: st.glued.len(),
            steps: st.step,
            sim_time_s: sim.time(),
            wall_time_s: self.obs.wall_before + session_wall,
            particle_steps_per_s: n as f64 * session_steps as f64 / session_wall.max(1e-9),
            threads: rayon::current_num_threads(),
            h_c_m: hb.map(|x| x.0),
            phi_bulk: hb.map(|x| x.1),
            h_c_settled_m: self.obs.settled.map(|x| x.0),
            phi_settled: self.obs.settled.map(|x| x.1),
            max_overlap_over_d: self.obs.max_overlap,
            kinetic_energy_j: st.kinetic_energy(&sim.model),
            mean_ux_m_s: st.kin.iter().map(|k| k.v.x).sum::<f64>() / n.max(1) as f64,
            rebuilds: sim.lists.rebuilds,
            steps_per_rebuild: st.step as f64 / sim.lists.rebuilds.max(1) as f64,
            neighbours_per_particle: sim.lists.entries_per_particle(n),
            profile_window_s: self.obs.slab.as_ref().map(|s| [s.t_first, s.t_last]),
            profile_samples: self.obs.slab.as_ref().map(|s| s.samples).unwrap_or(0),
            timing_s: timing,
            tether,
            extra,
        }
    }

    /// Figures of the CG probes: I_θ, P at y0 beside its hydrostatic value, the point probe.
    fn cg_summary(&self, hb: Option<(f64, f64)>) -> serde_json::Map<String, serde_json::Value> {
        use serde_json::json;
        let mut m = serde_json::Map::new();
        let sim = &self.sim;
        let (d_p, rho) = (sim.model.d_ref, sim.model.rho_ref);
        let gy = sim.model.gravity.y.abs();
        let floor = base_floor(&self.scene, sim);
        let y0 = self
            .scene
            .intruder
            .as_ref()
            .map(|i| i.y0)
            .or(self.scene.probes.point.as_ref().and_then(|p| p.y))
            .unwrap_or(0.1);
        if let (Some(cg), Some((h_c, phi))) = (&self.obs.probes.cg, hb) {
            let rows = cg.rows(d_p, rho);
            let b = Bagnold {
                floor,
                h_c,
                phi,
                gy,
                d_p,
                rho_p: rho,
            };
            if let Some((i, rms)) = b.fit(&rows) {
                m.insert("I_theta".into(), json!(i));
                m.insert("bagnold_fit_rms_m_s".into(), json!(rms));
            }
            let interp =
                |y: f64, f: &dyn Fn(&crate::probe::cg_profiles::CgRow) -> f64| -> Option<f64> {
                    let k = rows.iter().position(|r| r.y >= y)?;
                    if k == 0 {
                        return Some(f(&rows[0]));
                    }
                    let (a, c) = (&rows[k - 1], &rows[k]);
                    Some(f(a) + (y - a.y) / (c.y - a.y) * (f(c) - f(a)))
                };
            if let Some(p) = interp(y0, &|r| r.p) {
                m.insert("P_at_y0_pa".into(), json!(p));
            }
            m.insert(
                "P_hydrostatic_at_y0_pa".into(),
                json!(rho * phi * gy * (h_c - y0)),
            );
            m.insert("y0_m".into(), json!(y0));
            let mut rates = serde_json::Map::new();
            for nd in [7.0, 20.0, 34.0] {
                if floor + nd * d_p > h_c - 2.0 * d_p {
                    continue;
                }
                if let Some(g) = interp(floor + nd * d_p, &|r| r.gamma_dot) {
                    rates.insert(format!("{nd}_d_p"), json!(g));
                }
            }
            m.insert("shear_rate_per_s".into(), serde_json::Value::Object(rates));
            m.insert("cg_w_m".into(), json!(cg.w));
        }
        if let Some(p) = &self.obs.probes.point {
            let chans: Vec<serde_json::Value> = p
                .channels
                .iter()
                .map(|c| json!({"d_i_m": c.d_i, "w_p_m": c.w_p, "w_t_m": c.w_t, "mean_p_pa": c.mean_p(), "mean_t_j": c.mean_t(), "samples": c.p.len()}))
                .collect();
            m.insert("point_probe".into(), serde_json::Value::Array(chans));
        }
        m
    }
}

/// Whether a contact frame is written at the end of `step` (its force evaluation must then
/// be diagnostic: the frame is the evaluation's contact records).
fn contacts_due(scene: &Scene, step: u64) -> bool {
    scene
        .output
        .contacts
        .as_ref()
        .is_some_and(|c| step.is_multiple_of(c.every))
}

/// Height of the plate (the lowest floor), or of the lowest particle bottom without one [m].
fn base_floor(_scene: &Scene, sim: &Sim) -> f64 {
    let plate = sim
        .model
        .walls
        .iter()
        .filter(|w| w.up)
        .map(|w| w.y)
        .fold(f64::INFINITY, f64::min);
    if plate.is_finite() {
        plate
    } else {
        (0..sim.state.n())
            .map(|a| sim.state.kin[a].x.y - sim.state.radius[a])
            .fold(f64::INFINITY, f64::min)
    }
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
    };
    r.drive()
}

/// A fresh run's folder: refused when it holds a run, unless `--force`, which removes
/// granlift's outputs there (and only those) first.
fn clear_for_fresh_run(scene_path: &Path, opts: &RunOptions) -> Result<(), RunError> {
    let markers = run_folder::run_markers(&opts.out);
    if !opts.force {
        if markers.is_empty() {
            return Ok(());
        }
        return Err(RunError::Occupied(run_folder::refusal(
            &opts.out, &markers, scene_path,
        )));
    }
    if let Some(from) = &opts.from {
        let ck = checkpoint::path_of(from);
        let inside = |p: &Path| std::fs::canonicalize(p).ok();
        if inside(&ck).is_some()
            && inside(ck.parent().unwrap_or(Path::new("."))) == inside(&opts.out)
        {
            return Err(RunError::Occupied(format!(
                "--from {} is the checkpoint of the output folder {}, which --force would delete; \
                 copy it elsewhere first or write the new run into another --out folder",
                from.display(),
                opts.out.display()
            )));
        }
    }
    run_folder::clear(&opts.out).map_err(io("removing the old outputs (--force)"))?;
    Ok(())
}

fn fresh(scene: &Scene, opts: &RunOptions) -> Result<(Sim, Observers, Streams), RunError> {
    write_atomic(&opts.out.join("scene.ron"), to_ron(scene).as_bytes())
        .map_err(io("writing scene.ron"))?;
    let _ = std::fs::remove_file(opts.out.join("checkpoint.bin"));
    let sim = match &opts.from {
        None => Sim::new(scene.clone())?,
        Some(from) => {
            let ck = checkpoint::read_for(&checkpoint::path_of(from), scene)?;
            Sim::warm_start(scene.clone(), &ck)?
        }
    };
    let cols = thermo_columns();
    let thermo = CsvStream::create(
        &opts.out.join("thermo.csv"),
        &header_comments(
            scene,
            &sim,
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
    let tether = if sim.tethers.len() > 1 {
        Some(
            CsvStream::create(
                &opts.out.join("tether.csv"),
                &lattice_tether_header(scene, &sim),
                &lattice_tether_columns(sim.tethers.len())
                    .iter()
                    .map(String::as_str)
                    .collect::<Vec<_>>(),
            )
            .map_err(io("creating tether.csv"))?,
        )
    } else if let Some(t) = sim.tethers.first() {
        Some(
            CsvStream::create(
                &opts.out.join("tether.csv"),
                &header_comments(
                    scene,
                    &sim,
                    "tether",
                    &[
                        (
                            "spring",
                            &format!("F_s = -k_s (y - y0), k_s = {} N/m, y0 = {} m", t.k_s, t.y0),
                        ),
                        ("y_m", "intruder height [m]"),
                        ("spring_force_n", "F_s,y [N]"),
                    ],
                ),
                &["t_s", "y_m", "spring_force_n"],
            )
            .map_err(io("creating tether.csv"))?,
        )
    } else {
        None
    };
    let dump = match &scene.output.frames {
        Some(f) if f.dump => Some(
            CsvStream::create_raw(&opts.out.join("dump.lammpstrj"))
                .map_err(io("creating dump.lammpstrj"))?,
        ),
        _ => None,
    };
    let contacts = match &scene.output.contacts {
        Some(c) => {
            write_atomic(
                &opts.out.join("contacts_columns.txt"),
                crate::output::contacts::columns_text(&sim, c.every).as_bytes(),
            )
            .map_err(io("writing contacts_columns.txt"))?;
            Some(
                CsvStream::create_raw(&opts.out.join("contacts.dump"))
                    .map_err(io("creating contacts.dump"))?,
            )
        }
        None => None,
    };
    let mut streams = Streams {
        thermo,
        tether,
        dump,
        contacts,
    };
    // the initial state (step 0) as the first thermo row
    streams
        .thermo
        .row(&thermo_row(&sim))
        .map_err(io("writing thermo.csv"))?;
    Ok((sim, Observers::default(), streams))
}

fn resume(scene: &Scene, opts: &RunOptions) -> Result<(Sim, Observers, Streams), RunError> {
    let path = opts.out.join("checkpoint.bin");
    if !path.exists() {
        return Err(RunError::Refused(format!(
            "cannot resume: {} does not exist (run without --resume to start afresh)",
            path.display()
        )));
    }
    let ck = checkpoint::read_for(&path, scene)?;
    if ck.format != checkpoint::VERSION && !opts.quiet {
        eprintln!(
            "note: {} is in checkpoint {}: read without an integrity check; the next \
             checkpoint is written in format {}",
            path.display(),
            checkpoint::format_name(ck.format),
            checkpoint::VERSION
        );
    }
    let hash = scene_hash(scene);
    if ck.meta.scene_hash != hash {
        let old = std::fs::read_to_string(opts.out.join("scene.ron")).unwrap_or_default();
        let diff = crate::app::scene_diff::differences(&old, &to_ron(scene));
        return Err(RunError::Refused(format!(
            "cannot resume: the scene differs from the one the checkpoint was written with ({}).\n\
             Only `time.duration` and `output.checkpoint_wall_s` may change on resume; run the changed scene into a new --out folder.",
            if diff.is_empty() {
                "hash mismatch".to_string()
            } else {
                format!("changed: {}", diff.join(", "))
            }
        )));
    }
    let sim = Sim::from_checkpoint(scene.clone(), &ck)?;
    let obs: Observers = serde_json::from_value(ck.meta.observers.clone()).unwrap_or_default();
    let len = |k: &str| ck.meta.streams.get(k).copied().unwrap_or(0);
    let thermo = CsvStream::resume(&opts.out.join("thermo.csv"), len("thermo.csv"))
        .map_err(io("reopening thermo.csv"))?;
    let tether = if sim.tethers.is_empty() {
        None
    } else {
        Some(
            CsvStream::resume(&opts.out.join("tether.csv"), len("tether.csv"))
                .map_err(io("reopening tether.csv"))?,
        )
    };
    write_atomic(&opts.out.join("scene.ron"), to_ron(scene).as_bytes())
        .map_err(io("writing scene.ron"))?;
    let dump = match &scene.output.frames {
        Some(f) if f.dump => Some(
            CsvStream::resume(&opts.out.join("dump.lammpstrj"), len("dump.lammpstrj"))
                .map_err(io("reopening dump.lammpstrj"))?,
        ),
        _ => None,
    };
    let contacts = match &scene.output.contacts {
        Some(_) => Some(
            CsvStream::resume(&opts.out.join("contacts.dump"), len("contacts.dump"))
                .map_err(io("reopening contacts.dump"))?,
        ),
        None => None,
    };
    Ok((
        sim,
        obs,
        Streams {
            thermo,
            tether,
            dump,
            contacts,
        },
    ))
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

fn lattice_tether_header(scene: &Scene, sim: &Sim) -> Vec<String> {
    let t = sim.tethers[0];
    let n = sim.tethers.len();
    header_comments(
        scene,
        sim,
        "tether",
        &[
            (
                "spring",
                &format!(
                    "F_s = -k_s (y - y0) on each of {n} intruders (lattice), k_s = {} N/m, y0 = {} m",
                    t.k_s, t.y0
                ),
            ),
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
        ],
    )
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
    let gap = crate::world::intruder_lattice::min_surface_gap(&spheres, sim.model.lx, sim.model.lz)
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

/// The `summary.json` field of a run that its adaptive stop ended: `{step, target_se,
/// min_t_over_tau}`.
pub const UNTIL_SE_STOP: &str = "until_se_stop";

impl Runner<'_> {
    fn drive(&mut self) -> Result<Summary, RunError> {
        let total = self.sim.model.total_steps;
        let first = self.sim.state.step;
        let t_end = total as f64 * self.sim.model.dt;
        let mut progress = Progress::new(self.opts.quiet, first, total);
        let sc = self.scene.clone();
        let start = Instant::now();
        let mut last_ck = Instant::now();
        let mut session_steps = 0u64;
        let session_rebuilds_from = self.sim.lists.rebuilds;
        let watch_every = sc.watchdog.every;
        // the adaptive stop (`time.until_se`), checked at fixed step multiples only
        let stop = crate::app::adaptive_stop::StopRule::of(&sc);
        let mut stopped_at: Option<u64> = None;
        if !self.opts.resume {
            // a last good state exists from the start
            self.checkpoint(0.0)?;
        }
        while self.sim.state.step < total {
            let next = self.sim.state.step + 1;
            let diag = next.is_multiple_of(sc.output.thermo_every)
                || next.is_multiple_of(watch_every)
                || self.pcfg.due(next)
                || contacts_due(&sc, next);
            // decided before the step, so that a step whose end is observed is not fused
            let interrupted = self.interrupt.received().is_some()
                || self
                    .opts
                    .stop_after_steps
                    .is_some_and(|n| session_steps + 1 >= n);
            let ck_due =
                interrupted || last_ck.elapsed().as_secs_f64() >= sc.output.checkpoint_wall_s;
            // a run may end at a check step: its state must be synchronous (not fused)
            let stop_due = stop.as_ref().is_some_and(|r| r.due(next));
            if diag || ck_due || stop_due || self.observes(next, total) {
                self.sim.step(diag);
            } else {
                self.sim.step_fused(diag);
            }
            session_steps += 1;
            let t_obs = Instant::now();
            if next.is_multiple_of(watch_every)
                && let Err(d) =
                    watchdog::check(&sc, &self.sim.model, &self.sim.state, &self.sim.forces)
            {
                progress.finish();
                let msg = format!("{d}");
                let _ = write_atomic(&self.opts.out.join("diagnosis.txt"), msg.as_bytes());
                let _ = self.streams.lengths();
                return Err(RunError::Watchdog(
                    d,
                    self.opts.out.join("checkpoint.bin").display().to_string(),
                ));
            }
            self.observe(diag)?;
            self.sim.timers.add("output", t_obs.elapsed());
            if next.is_multiple_of(200) {
                progress.update(next, self.sim.time(), t_end, "");
            }
            // before the checkpoint of an interruption, so that a run interrupted at a check
            // step that reaches the target stops there on resume as well
            if let Some(rule) = &stop
                && stop_due
                && next < total
            {
                self.streams.lengths().map_err(io("flushing the outputs"))?;
                if rule
                    .reached(&self.opts.out.join("tether.csv"))
                    .map_err(RunError::Io)?
                {
                    if !self.opts.quiet {
                        eprintln!(
                            "until_se: the lift SE reached {} at step {next} (t = {:.4} s)",
                            rule.target_se,
                            self.sim.time()
                        );
                    }
                    stopped_at = Some(next);
                    break;
                }
            }
            if ck_due {
                // checkpoints only from a watchdog-clean state
                if let Err(d) =
                    watchdog::check(&sc, &self.sim.model, &self.sim.state, &self.sim.forces)
                {
                    progress.finish();
                    return Err(RunError::Watchdog(
                        d,
                        self.opts.out.join("checkpoint.bin").display().to_string(),
                    ));
                }
                if let (true, false, Some(sig)) =
                    (interrupted, self.opts.quiet, self.interrupt.received())
                {
                    progress.finish();
                    eprintln!(
                        "{}: writing a checkpoint (the same signal again exits at once)",
                        crate::app::interrupt::name(sig)
                    );
                }
                let t0 = Instant::now();
                self.checkpoint(start.elapsed().as_secs_f64())?;
                self.sim.timers.add("output", t0.elapsed());
                last_ck = Instant::now();
                if interrupted {
                    progress.finish();
                    let summary = self.summary(start.elapsed().as_secs_f64(), session_steps);
                    let _ = write_atomic(
                        &self.opts.out.join("summary.json"),
                        serde_json::to_string_pretty(&summary)
                            .unwrap_or_default()
                            .as_bytes(),
                    );
                    return Err(RunError::Interrupted {
                        signal: self.interrupt.received(),
                        step: self.sim.state.step,
                        t: self.sim.time(),
                        dir: self.opts.out.display().to_string(),
                        scene: self.scene_path.display().to_string(),
                    });
                }
            }
        }
        progress.finish();
        let wall = start.elapsed().as_secs_f64();
        self.checkpoint(wall)?;
        let mut summary = self.summary(wall, session_steps);
        if let (Some(step), Some(rule)) = (stopped_at, &stop) {
            // the mark that this run is complete although it ended before `duration`
            // (crate::app::sweep::finished)
            summary.extra.insert(
                UNTIL_SE_STOP.into(),
                serde_json::json!({
                    "step": step,
                    "target_se": rule.target_se,
                    "min_t_over_tau": rule.min_t_over_tau,
                }),
            );
        }
        write_atomic(
            &self.opts.out.join("summary.json"),
            serde_json::to_string_pretty(&summary)
                .unwrap_or_default()
                .as_bytes(),
        )
        .map_err(io("writing summary.json"))?;
        if !self.opts.quiet {
            eprintln!("{}", self.sim.timers.table(wall));
            eprintln!(
                "{} mobile particles, {} steps in {:.2} s: {:.3e} particle-steps/s on {} thread(s); {}",
                self.sim.state.n(),
                session_steps,
                wall,
                summary.particle_steps_per_s,
                summary.threads,
                rebuild_line(
                    self.sim.lists.rebuilds - session_rebuilds_from,
                    session_steps,
                    self.sim.lists.rebuilds
                )
            );
        }
        Ok(summary)
    }
}

#[cfg(test)]
mod tests {
    use super::rebuild_line;

    /// A run from a developed flow reports its own rebuilds, not the flow's total.
    #[test]
    fn the_end_line_counts_this_runs_rebuilds() {
        assert_eq!(
            rebuild_line(33, 1995, 61400),
            "33 list rebuilds in this run, one every 60 steps (61400 since t = 0)"
        );
        assert_eq!(
            rebuild_line(40, 4000, 40),
            "40 list rebuilds, one every 100 steps"
        );
        assert_eq!(rebuild_line(0, 10, 0), "0 list rebuilds");
    }
}
