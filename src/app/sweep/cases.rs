//! The cases of a sweep (every d_I/d_p × ρ_I/ρ_p × θ × y0 × seed × lattice × lane spring) and the
//! scenes derived for them from the base scene: the developing run of (θ, seed), its
//! reference run (the point probe at y0 for every d_I, the CG profiles) and each intruder
//! case, which starts from the developed state with its intruder inserted.

use super::file::Sweep;
use crate::scene::schema::*;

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
    /// Lane spring k_z [N/m] of every intruder; 0: free in z (the paper's set-up).
    pub lane_k_z: f64,
}

impl Case {
    /// The case's name in folders and files; a lattice case ends in `_L{nx}x{nz}`, a case
    /// with a lane spring in `_kz{k_z}` (a single
    /// intruder's tag is as before lattices existed).
    pub fn tag(&self) -> String {
        let l = match self.lattice {
            (1, 1) => String::new(),
            (nx, nz) => format!("_L{nx}x{nz}"),
        };
        let kz = match self.lane_k_z {
            0.0 => String::new(),
            k => format!("_kz{k}"),
        };
        format!(
            "d{}_r{}_th{}_y{}_s{}{l}{kz}",
            self.d, self.rho, self.theta, self.y0, self.seed
        )
    }
}

/// The tether cadence of every case [steps].
pub(super) const CASE_TETHER_EVERY: u64 = 10;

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
                            for &lane_k_z in &sw.lane_k_z {
                                v.push(Case {
                                    d,
                                    rho,
                                    theta,
                                    y0,
                                    seed,
                                    lattice: (l.nx, l.nz),
                                    lane_k_z,
                                });
                            }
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
        k_z: (c.lane_k_z > 0.0).then_some(c.lane_k_z),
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
