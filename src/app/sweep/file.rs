//! The sweep file: its schema (every field named in docs/scenes.md), reading it with the
//! `sweep.*` overrides of `--set`, and the validation of its own numbers and of every scene
//! it derives from its base scene, so that all the input problems show before anything
//! runs.

use super::cases::CASE_TETHER_EVERY;
use super::check as sweep_check;
use crate::scene::schema::*;
use crate::scene::{SceneError, load};
use serde::{Deserialize, Serialize};
use std::path::Path;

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
    pub slurm: Option<super::slurm_site::Site>,
    /// Intruder lattices: every case is run with each (`IntruderLattice(nx, nz)`: nx·nz
    /// intruders at y0, see docs/statistics.md); default one intruder.
    #[serde(default = "one_intruder")]
    pub lattices: Vec<IntruderLattice>,
    /// Lane springs k_z [N/m]: every case is run with each (0: free in z, the paper's
    /// set-up; k_z > 0 holds each intruder to the z of its lattice site, so that a lattice's
    /// intruders cannot drift into one another; docs/statistics.md); default [0.0].
    #[serde(default = "free_in_z")]
    pub lane_k_z: Vec<f64>,
    /// Adaptive stop of every case: `UntilSe(se, check_every)` ends a case when its lift SE
    /// reaches `se` (checked at multiples of `check_every` steps, a multiple of the cases'
    /// tether cadence of 10 steps); `measure` is then the cap. See docs/statistics.md.
    #[serde(default)]
    pub until_se: Option<UntilSe>,
}

fn free_in_z() -> Vec<f64> {
    vec![0.0]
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

/// Read a sweep file (no overrides, no validation).
pub fn load_sweep(path: &Path) -> Result<Sweep, String> {
    let sw = load_sweep_with(path, &[]).map_err(|e| format!("{:?}", miette::Report::new(e)))?;
    check_until_se(path, &sw)?;
    Ok(sw)
}

/// The adaptive stop of a sweep file: a positive SE target, checked at multiples of the
/// cases' tether cadence.
pub(super) fn check_until_se(path: &Path, sw: &Sweep) -> Result<(), String> {
    if let Some(u) = &sw.until_se
        && (!(u.se.is_finite()
            && u.se > 0.0
            && u.min_t_over_tau.is_finite()
            && u.min_t_over_tau >= 0.0
            && u.min_avg_s.is_finite()
            && u.min_avg_s >= 0.0)
            || u.check_every == 0
            || !u.check_every.is_multiple_of(CASE_TETHER_EVERY))
    {
        return Err(format!(
            "{}: until_se: se must be a positive number (got {}), min_t_over_tau and min_avg_s zero or positive (got {} and {}) and check_every a positive multiple of {CASE_TETHER_EVERY} steps (got {})",
            path.display(),
            u.se,
            u.min_t_over_tau,
            u.min_avg_s,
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
