//! The RON scene schema: what a user writes in `scenes/*.ron`.
//!
//! Every quantity is in SI units (m, kg, s, N). Fields that carry a dimensionless multiple of
//! a diameter end in `_d`. Structs reject unknown fields, so a typo is an error with the list
//! of allowed names. Defaults are filled in by serde and written out in full to the run's
//! `scene.ron`, so the file in a run folder is always the complete scene as run.

pub use crate::systems::contact::rolling::RollingModel;
use serde::{Deserialize, Serialize};

/// A complete simulation scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A short name, used in output headers.
    pub name: String,
    /// Seed of every random choice made while building the scene (packing jitter, base
    /// positions, initial velocities). Same seed → bit-identical run.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// The periodic box.
    pub domain: Domain,
    /// Gravity in the chute frame.
    pub gravity: Gravity,
    /// The particle species (size and material density) used by bed, base and particles.
    pub species: Vec<Species>,
    /// The contact law for every pair (sphere–sphere and sphere–wall).
    pub contact: Contact,
    /// The bed: many mobile particles from a generated loose packing.
    #[serde(default)]
    pub bed: Option<Bed>,
    /// Mobile particles placed one by one (small test scenes).
    #[serde(default)]
    pub particles: Vec<Particle>,
    /// Glued (frozen) spheres placed one by one: they never move, they take part in contacts.
    #[serde(default)]
    pub glued: Vec<Glued>,
    /// The rough base: glued spheres placed at random on the bottom plate.
    #[serde(default)]
    pub base: Option<RoughBase>,
    /// Flat horizontal walls (planes y = const).
    #[serde(default)]
    pub walls: Vec<Wall>,
    /// The spring-tethered intruder of the lift experiment.
    #[serde(default)]
    pub intruder: Option<Intruder>,
    /// Time step, duration and integrator.
    pub time: Time,
    /// Neighbour-list settings.
    #[serde(default)]
    pub neighbour: Neighbour,
    /// What to write and how often.
    #[serde(default)]
    pub output: Output,
    /// Coarse-graining probes (profiles, intruder point probe).
    #[serde(default)]
    pub probes: Probes,
    /// Numerical safety limits (watchdog).
    #[serde(default)]
    pub watchdog: Watchdog,
}

fn default_seed() -> u64 {
    1
}

/// The simulation box: periodic in x and z, open at the top (y).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Periodic length in x, the flow direction [m].
    pub lx: f64,
    /// Periodic length in z, the vorticity direction [m].
    pub lz: f64,
}

/// Gravity `g = |g| (sin θ, −cos θ, 0)` in the chute frame (x down the slope, y normal to it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gravity {
    /// Magnitude |g| [m/s²].
    #[serde(default = "default_g")]
    pub g: f64,
    /// Inclination θ of the chute [degrees].
    pub theta_deg: f64,
}

fn default_g() -> f64 {
    9.81
}

/// A particle species: one size, one material density.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Species {
    /// Name used by `bed`, `base`, `particles` and `glued`.
    pub name: String,
    /// Diameter [m].
    pub diameter: f64,
    /// Material density ρ [kg/m³].
    pub density: f64,
}

/// The contact law: one sub-model per slot, as in LAMMPS' `pair_style granular`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Elastic normal force.
    pub normal: NormalModel,
    /// Normal dissipation.
    pub damping: DampingModel,
    /// Tangential force (friction).
    pub tangential: TangentialModel,
    /// Rolling resistance (a torque against relative rolling); none unless given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rolling: Option<RollingModel>,
    /// If true the total normal force is clipped at zero, so it never turns attractive at the
    /// end of a contact (LIGGGHTS `limitForce`). Default false, as LIGGGHTS.
    #[serde(default)]
    pub limit_force: bool,
}

/// Elastic normal force models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum NormalModel {
    /// Eq. (8) as written: F = k_n sqrt(δ/(4R*)) δ. `k_n` [N/m].
    Hertz { k_n: f64 },
    /// Linear spring F = k_n δ. `k_n` [N/m].
    Hooke { k_n: f64 },
}

/// Normal damping models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum DampingModel {
    /// Eq. (8): F = −γ_n sqrt(m*) (δ/(4R*))^(1/4) u_n. `gamma_n` [(N/m)^(1/2)].
    Eq8 { gamma_n: f64 },
    /// Damping chosen so a binary collision has restitution `e` at every speed: for Hertz
    /// γ_n = sqrt(5) |β| sqrt(k_n) with the Eq. (8) form, for Hooke the linear dashpot
    /// η_n = 2 |β| sqrt(m* k_n); β = ln e / sqrt(ln² e + π²).
    Restitution { e: f64 },
    /// No normal damping (elastic collisions).
    Undamped,
}

/// Tangential (friction) models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum TangentialModel {
    /// Eq. (9) read as LIGGGHTS: F_t = −k_t sqrt(δ_n/(4R*)) ξ − γ_t sqrt(m*) (δ_n/(4R*))^(1/4) u_t,
    /// ξ the accumulated tangential displacement, |F_t| ≤ μ |F_n|.
    /// `k_t` [N/m], `gamma_t` [(N/m)^(1/2)], `mu` [-].
    Eq9History { k_t: f64, gamma_t: f64, mu: f64 },
    /// Linear history spring: F_t = −k_t ξ − η_t u_t, |F_t| ≤ μ |F_n|.
    /// `k_t` [N/m], `eta_t` [kg/s], `mu` [-].
    LinearHistory { k_t: f64, eta_t: f64, mu: f64 },
    /// No tangential force: no friction, no contact history, no torques.
    Frictionless,
}

/// A bed of many mobile particles, generated as a loose packing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bed {
    /// Species of the bed particles.
    pub species: String,
    /// Number of mobile bed particles.
    pub count: usize,
    /// How the initial loose packing is made.
    #[serde(default)]
    pub packing: Packing,
}

/// A loose, non-overlapping initial packing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Packing {
    /// Lattice spacing in bed diameters (> 1 + 2 jitter_d so that nothing overlaps).
    #[serde(default = "default_spacing")]
    pub spacing_d: f64,
    /// Random displacement of each lattice site, uniform in ±jitter_d diameters per axis.
    #[serde(default = "default_jitter")]
    pub jitter_d: f64,
    /// Height of the lowest lattice layer above the top of the base (or the plate) [m].
    /// Default: one bed diameter.
    #[serde(default)]
    pub gap: Option<f64>,
    /// Random initial speed, uniform in ±speed per component [m/s].
    #[serde(default = "default_speed")]
    pub speed: f64,
}

impl Default for Packing {
    fn default() -> Self {
        Packing {
            spacing_d: default_spacing(),
            jitter_d: default_jitter(),
            gap: None,
            speed: default_speed(),
        }
    }
}

fn default_spacing() -> f64 {
    1.1
}
fn default_jitter() -> f64 {
    0.04
}
fn default_speed() -> f64 {
    0.05
}

/// One mobile particle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Particle {
    pub species: String,
    /// Centre [m].
    pub position: (f64, f64, f64),
    /// Velocity [m/s].
    #[serde(default)]
    pub velocity: (f64, f64, f64),
    /// Angular velocity [rad/s].
    #[serde(default)]
    pub omega: (f64, f64, f64),
}

/// One glued sphere: it never moves; contacts with it use the mobile partner's mass as m*.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Glued {
    pub species: String,
    /// Centre [m].
    pub position: (f64, f64, f64),
}

/// The rough base: glued spheres resting on the bottom plate at random, non-overlapping
/// positions (random sequential addition in the periodic x–z plane, from the scene seed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoughBase {
    /// Species of the glued base spheres.
    pub species: String,
    /// Area coverage: N π r_w² / (l_x l_z), in (0, 0.54] (random sequential addition jams
    /// at 0.547).
    pub coverage: f64,
    /// Height of the plate the spheres rest on [m] (their centres are at plate_y + r_w).
    #[serde(default)]
    pub plate_y: f64,
}

/// A flat wall: the plane y = `y`, pushing particles towards `facing`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// Height of the plane [m].
    pub y: f64,
    /// Side on which the particles are.
    pub facing: Facing,
}

/// Which side of a wall the particles live on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Facing {
    /// Particles above the wall (a floor).
    Up,
    /// Particles below the wall (a ceiling).
    Down,
}

/// The intruder: a sphere whose height is held by a virtual spring F_s = −k_s (y − y0) e_y,
/// free in x and z and free to rotate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Intruder {
    /// Diameter d_I [m].
    pub diameter: f64,
    /// Density ρ_I [kg/m³].
    pub density: f64,
    /// Spring anchor height y0 [m].
    pub y0: f64,
    /// Spring constant k_s [N/m].
    #[serde(default = "default_ks")]
    pub k_s: f64,
    /// Initial x [m] (default: box centre).
    #[serde(default)]
    pub x: Option<f64>,
    /// Initial z [m] (default: box centre).
    #[serde(default)]
    pub z: Option<f64>,
    /// Several identical tethered intruders at the same y0 on an nx × nz lattice (one per
    /// cell, centred on (x, z)); `None` is one intruder. Left out of the written form when
    /// absent, so that single-intruder scenes (and their hashes) are unchanged. See
    /// `world/intruder_lattice.rs` and docs/statistics.md.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lattice: Option<IntruderLattice>,
}

/// The intruder lattice: nx intruders along x (the flow), nz along z, spaced l_x/nx and
/// l_z/nz.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntruderLattice {
    pub nx: u32,
    pub nz: u32,
}

fn default_ks() -> f64 {
    80.0
}

/// Time stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Time step [s].
    pub dt: f64,
    /// Simulated time of the run, settling included [s].
    pub duration: f64,
    /// The step scheme.
    #[serde(default)]
    pub integrator: Integrator,
    /// An optional settling phase at the start with another inclination.
    #[serde(default)]
    pub settle: Option<Settle>,
    /// Allow dt > t_c/10 (for deliberate accuracy and stability studies only).
    #[serde(default)]
    pub unsafe_dt: bool,
    /// Adaptive stop of an intruder run: end as soon as the lift SE reaches a target
    /// (`duration` is then the time cap). See docs/statistics.md. Left out of the written
    /// form when absent, so that the scenes (and their hashes) of runs without it are unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until_se: Option<UntilSe>,
}

/// The adaptive stop: the lift's SE (over the tether series from the averaging start
/// `output.profiles.start`) is evaluated at the steps that are multiples of `check_every`,
/// and the run ends at the first such step where it is at most `se` and the average spans at
/// least `min_t_over_tau` integrated correlation times (an SE over fewer is not trusted: the
/// estimate of τ itself is then too uncertain, docs/statistics.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UntilSe {
    /// Target SE of F_lift/(m_I g_y).
    pub se: f64,
    /// Check cadence [steps]; a multiple of `output.tether_every`.
    #[serde(default = "default_check_every")]
    pub check_every: u64,
    /// The least T/τ (averaging time over correlation time) at which the run may stop.
    #[serde(default = "default_min_t_over_tau")]
    pub min_t_over_tau: f64,
}

fn default_check_every() -> u64 {
    10_000
}

fn default_min_t_over_tau() -> f64 {
    50.0
}

/// The step scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Integrator {
    /// Common velocity Verlet: contact forces at x(t+dt) with the half-step velocities.
    #[default]
    VelocityVerlet,
    /// The synchronized step of Vyas et al. (2025) / LAMMPS `synchronized_verlet`: contact
    /// kinematics at the half step, forces along the full-step normal.
    Synchronized,
}

/// A settling phase: gravity uses `theta_deg` until `duration`, then the scene's θ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settle {
    /// Length of the settling phase [s].
    pub duration: f64,
    /// Inclination during settling [degrees].
    #[serde(default)]
    pub theta_deg: f64,
}

/// Neighbour-list settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Neighbour {
    /// Verlet skin [m]; `None` means 0.4 bed diameters.
    #[serde(default)]
    pub skin: Option<f64>,
    /// When the list is rebuilt.
    #[serde(default)]
    pub rebuild: Rebuild,
    /// Particles per force block, on average: a bed of n particles has ⌈n / block⌉ blocks,
    /// whose boundaries are placed at every list build at equal estimated work (per
    /// particle: its list entries plus 8 × its contacts), so a dense bottom block holds
    /// fewer particles than a dilute top one. Results depend on the blocks (summation
    /// order) but not on the thread count. Blocks are the parallel tasks of the contact and
    /// end-of-step passes; a touching pair across two blocks goes through a buffer, so
    /// larger blocks mean fewer such pairs but fewer tasks. The default 8192 gives chute25
    /// (16,000 particles) two blocks, one per core; with more threads on a small scene,
    /// choose about n / threads.
    #[serde(default = "default_block")]
    pub block: usize,
}

impl Default for Neighbour {
    fn default() -> Self {
        Neighbour {
            skin: None,
            rebuild: Rebuild::default(),
            block: default_block(),
        }
    }
}

fn default_block() -> usize {
    8192
}

/// Rebuild criteria; all are exact (no contact can be missed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Rebuild {
    /// Rebuild when a particle has moved more than half the skin since the last build.
    Displacement,
    /// Rebuild when a particle has moved more than half the skin relative to the mean
    /// displacement of all mobile particles (pair distances are invariant under a common
    /// translation).
    MeanFlow,
    /// Rebuild when the displacements relative to the mean flow profile u_x(y) measured at
    /// the last build, plus the shear that profile implies across a neighbour distance, could
    /// have closed the skin: 2 max|x − x_ref − U(y_ref) t e_x| + G t (c + s) ≥ s, with G the
    /// profile's largest shear rate, c the largest contact distance, s the skin.
    #[default]
    Advected,
}

/// Outputs and their cadences.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// `thermo.csv` row every this many steps.
    #[serde(default = "default_thermo_every")]
    pub thermo_every: u64,
    /// `tether.csv` row every this many steps (intruder scenes).
    #[serde(default = "default_tether_every")]
    pub tether_every: u64,
    /// Time-averaged slab profiles along y.
    #[serde(default)]
    pub profiles: SlabProfiles,
    /// Checkpoint every this many wall-clock seconds (and always at the end).
    #[serde(default = "default_checkpoint_wall_s")]
    pub checkpoint_wall_s: f64,
    /// Particle frames for ParaView / OVITO.
    #[serde(default)]
    pub frames: Option<Frames>,
    /// The contact network as a LAMMPS `dump local` (`contacts.dump`); not written into
    /// `scene.ron` when absent, so that scenes without it keep their hash.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contacts: Option<Contacts>,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            thermo_every: default_thermo_every(),
            tether_every: default_tether_every(),
            profiles: SlabProfiles::default(),
            checkpoint_wall_s: default_checkpoint_wall_s(),
            frames: None,
            contacts: None,
        }
    }
}

fn default_thermo_every() -> u64 {
    1000
}
fn default_tether_every() -> u64 {
    10
}
fn default_checkpoint_wall_s() -> f64 {
    300.0
}

/// Slab profiles: solid fraction, mean u_x and the weight of material above, averaged in
/// time from `start`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlabProfiles {
    /// Slab width [m]; `None` means half a bed diameter.
    #[serde(default)]
    pub bin: Option<f64>,
    /// Sample every this many steps.
    #[serde(default = "default_profile_every")]
    pub every: u64,
    /// Start of the averaging window [s]; `None` means the second half of the run.
    #[serde(default)]
    pub start: Option<f64>,
}

impl Default for SlabProfiles {
    fn default() -> Self {
        SlabProfiles {
            bin: None,
            every: default_profile_every(),
            start: None,
        }
    }
}

fn default_profile_every() -> u64 {
    100
}

/// Particle frames.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frames {
    /// A frame every this many steps.
    pub every: u64,
    /// Write VTK PolyData (`frames/frame_*.vtp` and `frames.pvd`) for ParaView.
    #[serde(default = "yes")]
    pub vtk: bool,
    /// Write a LAMMPS-style text dump (`dump.lammpstrj`) for OVITO.
    #[serde(default = "yes")]
    pub dump: bool,
}

/// The contact network output (see [`crate::output::contacts`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contacts {
    /// Every this many steps.
    pub every: u64,
}

fn yes() -> bool {
    true
}

/// Coarse-graining probes (Eq. 10–11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Probes {
    /// CG profiles along y.
    #[serde(default)]
    pub profiles: Option<CgProfiles>,
    /// The point probe at the intruder (or at the same height in a reference run).
    #[serde(default)]
    pub point: Option<PointProbe>,
    /// The w study of Fig. 3: σ_yy and T against w/d_p at one height.
    #[serde(default)]
    pub w_study: Option<WStudy>,
}

/// CG profiles: spheres of radius `w` at the centres of the slab bins
/// (`output.profiles.bin`), each height averaged over `centres`² positions in the periodic
/// x–z plane and over time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CgProfiles {
    /// CG radius w [m]; `None` means one bed diameter.
    #[serde(default)]
    pub w: Option<f64>,
    /// Number of centres per height on a regular grid in x–z (`n × n`).
    #[serde(default = "default_centres")]
    pub centres: usize,
    /// Sample every this many steps.
    #[serde(default = "default_cg_every")]
    pub every: u64,
    /// Start of the averaging window [s]; `None` means the second half of the run.
    #[serde(default)]
    pub start: Option<f64>,
}

fn default_centres() -> usize {
    4
}
fn default_cg_every() -> u64 {
    1000
}

/// The point probe: P with w = (d_I + d_p)/2 and T with w = r_I + d_p, at the intruder's
/// centre (or at (x, y0, z) of a reference run, for which `diameter` names the intruder size).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointProbe {
    /// Sample every this many steps.
    #[serde(default = "default_point_every")]
    pub every: u64,
    /// Intruder diameters d_I [m] whose CG radii to use in a reference run (no intruder).
    /// Ignored in an intruder run (the intruder's own d_I is used).
    #[serde(default)]
    pub reference_diameters: Vec<f64>,
    /// Height of the probe in a reference run [m] (default: the intruder y0 or 0.1 m).
    #[serde(default)]
    pub y: Option<f64>,
    /// Start of the sampling window [s]; `None` means the second half of the run.
    #[serde(default)]
    pub start: Option<f64>,
    /// Histogram bin width for P [Pa].
    #[serde(default = "default_hist_bin")]
    pub histogram_bin_pa: f64,
    /// CG radii of the pressure scan as multiples of w_P = d̄ (every reading's parts are
    /// written for each; `docs/delta-p.md`).
    #[serde(default = "default_w_scan")]
    pub w_scan: Vec<f64>,
    /// The reading of Eq. (10) behind the probe's `p_pa` and `temperature_j` in an intruder
    /// run (default: Eq. 10 as written, all contacts, bed kinetic part, sphere volume).
    #[serde(default)]
    pub reading: crate::probe::readings::Reading,
}

fn default_w_scan() -> Vec<f64> {
    crate::probe::point::W_SCAN.to_vec()
}

fn default_point_every() -> u64 {
    1000
}
fn default_hist_bin() -> f64 {
    50.0
}

/// Fig. 3: σ_yy and T against w/d_p at height `y`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WStudy {
    /// Height [m].
    pub y: f64,
    /// CG radii in bed diameters.
    pub w_d: Vec<f64>,
    /// Sample every this many steps.
    #[serde(default = "default_cg_every")]
    pub every: u64,
    /// Centres per sample on an n × n grid in x–z.
    #[serde(default = "default_centres")]
    pub centres: usize,
    /// Start of the averaging window [s]; `None` means the second half of the run.
    #[serde(default)]
    pub start: Option<f64>,
}

/// Limits that stop a run with a diagnosis instead of producing garbage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Watchdog {
    /// Largest allowed overlap over the smaller diameter of the pair.
    #[serde(default = "default_max_overlap")]
    pub max_overlap_d: f64,
    /// Check every this many steps.
    #[serde(default = "default_watch_every")]
    pub every: u64,
}

impl Default for Watchdog {
    fn default() -> Self {
        Watchdog {
            max_overlap_d: default_max_overlap(),
            every: default_watch_every(),
        }
    }
}

fn default_max_overlap() -> f64 {
    0.25
}
fn default_watch_every() -> u64 {
    100
}
