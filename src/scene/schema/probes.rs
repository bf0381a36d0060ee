//! The coarse-graining probes (Eq. 10–11): the CG profiles along y, the point probe at the
//! intruder's height (one channel per intruder diameter and width) and the study of the
//! coarse-graining width w.

use serde::{Deserialize, Serialize};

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
    pub reading: super::reading::Reading,
}

/// The default w scan of the point probe: w/d̄ from 0.9 to 1.3.
pub const W_SCAN: [f64; 7] = [0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3];

fn default_w_scan() -> Vec<f64> {
    W_SCAN.to_vec()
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
