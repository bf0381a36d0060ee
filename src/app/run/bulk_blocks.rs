//! The block series of a run's bulk figures (`probe::block_series`), so that `summary.json`
//! gives each with its SE, τ and averaging time under `bulk_se`:
//! - from every block of 5 slab samples: h_c [m] and the bulk φ (`surface_and_bulk` of the
//!   block's own profile: the core 5 d_p from plate and surface);
//! - from every block of 5 CG samples: I_θ (the Bagnold fit of the block's u_x with h_c and
//!   φ of the slab profile accumulated so far: their errors, ~0.1 %, are left out of I_θ's),
//!   μ = |σ_xy|/P at the first CG height ≥ y0 (where `lift` reads `mu_bulk`) and P at y0
//!   [Pa] (interpolated, as `P_at_y0_pa`).
//!
//! The values quoted beside them (`h_c_m`, `phi_bulk`, `I_theta`, …) stay those of the whole
//! average; see the module doc of `probe::block_series` for why the block SE is theirs.

use super::Runner;
use super::observe::base_floor;
use crate::lift::stats::Average;
use crate::probe::block_series::BlockSeries;
use crate::probe::cg_profiles::{Bagnold, CgProfiles, interpolate};
use crate::probe::slab::{SlabAccumulator, surface_and_bulk};
use serde::{Deserialize, Serialize};

/// The figures of the slab blocks, in column order.
pub const SLAB_FIGURES: [&str; 2] = ["h_c_m", "phi_bulk"];
/// The figures of the CG blocks, in column order.
pub const CG_FIGURES: [&str; 3] = ["I_theta", "mu_at_y0", "P_at_y0_pa"];

/// The block series a checkpoint carries.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct BulkBlocks {
    pub slab: BlockSeries<SlabAccumulator>,
    pub cg: BlockSeries<CgProfiles>,
}

impl Runner<'_> {
    /// The height of the point probe and the CG figures at y0: the intruder's y0, else the
    /// point probe's y, else 0.1 m.
    pub(super) fn probe_height(&self) -> f64 {
        self.scene
            .intruder
            .as_ref()
            .map(|i| i.y0)
            .or(self.scene.probes.point.as_ref().and_then(|p| p.y))
            .unwrap_or(0.1)
    }

    /// The Bagnold profile of this run's flow for a surface h_c [m] and bulk φ.
    pub(super) fn bagnold(&self, h_c: f64, phi: f64) -> Bagnold {
        let m = &self.sim.model;
        Bagnold {
            floor: base_floor(&self.scene, &self.sim),
            h_c,
            phi,
            gy: m.gravity.y.abs(),
            d_p: m.d_ref,
            rho_p: m.rho_ref,
        }
    }

    /// After a slab sample: close a block if one is complete.
    pub(super) fn slab_block(&mut self) {
        let (floor, d) = (base_floor(&self.scene, &self.sim), self.sim.model.d_ref);
        let area = self.sim.model.lx * self.sim.model.lz;
        if let Some(s) = &self.obs.slab {
            self.obs.blocks.slab.after_sample(s, |b| {
                surface_and_bulk(&b.rows(area), floor, d)
                    .map_or(vec![f64::NAN; 2], |(h, phi)| vec![h, phi])
            });
        }
    }

    /// After a probe sample: close a CG block if one is complete.
    pub(super) fn cg_block(&mut self) {
        let m = &self.sim.model;
        let (floor, d_p, rho) = (base_floor(&self.scene, &self.sim), m.d_ref, m.rho_ref);
        let y0 = self.probe_height();
        let bagnold = self
            .obs
            .slab
            .as_ref()
            .and_then(|s| surface_and_bulk(&s.rows(m.lx * m.lz), floor, d_p))
            .map(|(h_c, phi)| self.bagnold(h_c, phi));
        let Some(cg) = &self.obs.probes.cg else {
            return;
        };
        self.obs.blocks.cg.after_sample(cg, |b| {
            let rows = b.rows(d_p, rho);
            let i = bagnold.and_then(|b| b.fit(&rows)).map(|x| x.0);
            let mu = rows.iter().find(|r| r.y >= y0).map(|r| r.mu);
            let p = interpolate(&rows, y0, |r| r.p);
            [i, mu, p].map(|x| x.unwrap_or(f64::NAN)).to_vec()
        });
    }

    /// Each bulk figure's block average over the whole series (absent where a series is
    /// under 32 blocks or holds a non-finite block value).
    pub(super) fn bulk_se(&self) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        let mut put = |name: &str, a: Option<Average>| {
            if let Some(a) = a {
                m.insert(name.into(), serde_json::to_value(a).unwrap_or_default());
            }
        };
        let all = (f64::NEG_INFINITY, f64::INFINITY);
        for (j, name) in SLAB_FIGURES.iter().enumerate() {
            put(name, self.obs.blocks.slab.average(j, all.0, all.1));
        }
        for (j, name) in CG_FIGURES.iter().enumerate() {
            put(name, self.obs.blocks.cg.average(j, all.0, all.1));
        }
        m
    }
}
