//! The block series of a run's bulk figures (`probe::block_series`), so that `summary.json`
//! gives each with its SE, τ and averaging time under `bulk_se`:
//! - from every block of 5 slab samples: h_c [m] and the bulk φ (`surface_and_bulk` of the
//!   block's own profile: the core 5 d_p from plate and surface);
//! - from every block of 5 CG samples: I_θ (the Bagnold fit of the block's u_x with h_c and
//!   φ of the slab profile accumulated so far: their errors, ~0.1 %, are left out of I_θ's),
//!   μ = |σ_xy|/P at the first CG height ≥ y0 (where `lift` reads `mu_bulk`) and P at y0
//!   [Pa] (interpolated, as `P_at_y0_pa`).
//!
//! And the profiles height by height (`profiles_se.csv`, beside `profiles.csv`): the SE of
//! each slab row's φ, u_x and weight above, and of each CG row's P, σ_yy, σ_xy, T, φ, u_x and
//! μ, from [`MergingBlocks`] (64–128 blocks of equal length over the whole profile window).
//!
//! The values quoted beside them (`h_c_m`, `phi_bulk`, `I_theta`, …) stay those of the whole
//! average; see the module doc of `probe::block_series` for why the block SE is theirs.

use super::Runner;
use super::accumulators::base_floor;
use crate::probe::block_series::{BlockSeries, MergingBlocks};
use crate::probe::cg_profiles::{Bagnold, CgProfiles, interpolate};
use crate::probe::slab::{SlabAccumulator, surface_and_bulk};
use crate::stats::Average;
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
    /// The profiles height by height (absent in older checkpoints).
    #[serde(default)]
    pub slab_rows: MergingBlocks<SlabAccumulator>,
    #[serde(default)]
    pub cg_rows: MergingBlocks<CgProfiles>,
}

/// The slab profile's quantities in `profiles_se.csv`, in column order.
const SLAB_ROWS: [&str; 3] = ["phi", "ux_m_s", "weight_above_pa"];
/// The CG profile's quantities in `profiles_se.csv`, in column order.
const CG_ROWS: [&str; 7] = [
    "cg_p_pa",
    "cg_syy_pa",
    "cg_sxy_pa",
    "cg_t_j",
    "cg_phi",
    "cg_ux_m_s",
    "mu_bulk",
];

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
            self.obs.blocks.slab_rows.after_sample(s, |b| {
                let rows = b.rows(area);
                let mut v: Vec<f64> = rows.iter().map(|r| r.phi).collect();
                v.extend(rows.iter().map(|r| r.ux));
                v.extend(rows.iter().map(|r| r.weight_above));
                v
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
        self.obs.blocks.cg_rows.after_sample(cg, |b| {
            let rows = b.rows(d_p, rho);
            let fields: [fn(&crate::probe::cg_profiles::CgRow) -> f64; 7] = [
                |r| r.p,
                |r| r.syy,
                |r| r.sxy,
                |r| r.temperature,
                |r| r.phi,
                |r| r.ux,
                |r| r.mu,
            ];
            fields
                .iter()
                .flat_map(|f| rows.iter().map(f).collect::<Vec<_>>())
                .collect()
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

    /// `profiles_se.csv`: the SE of every profile row (`None` before the profiles have 32
    /// blocks). Heights as in `profiles.csv`; an empty field where a row's series is under 32
    /// blocks or not finite (an empty slab, a CG sphere without particles).
    pub(super) fn profiles_se_csv(&self) -> Option<String> {
        let slab = self.obs.slab.as_ref()?;
        let sb = &self.obs.blocks.slab_rows;
        if sb.t.len() < 32 {
            return None;
        }
        let nb = slab.n_half / 2;
        let cb = &self.obs.blocks.cg_rows;
        let nh = self.obs.probes.cg.as_ref().map_or(0, |c| c.heights.len());
        let with_cg = cb.t.len() >= 32 && nh == nb;
        let mut s = format!(
            "# granlift {} profiles_se.csv of scene {}: the standard error of each row of profiles.csv\n# {}\n",
            env!("CARGO_PKG_VERSION"),
            self.scene.name,
            crate::output::provenance::Provenance::current().header_line()
        );
        s += &format!("# slab rows: {}\n", span(sb));
        if with_cg {
            s += &format!("# CG rows: {}\n", span(cb));
        }
        s += "# columns: y_m (the slab centre); <q>_se: the SE of profiles.csv's <q> at that height, from the block values with their correlation (docs/statistics.md, \"The model inputs\"); <q>_t_over_tau: the averaging time over the correlation time (resolved at 50 or more)\n";
        let names: Vec<&str> = SLAB_ROWS
            .iter()
            .chain(if with_cg { CG_ROWS.iter() } else { [].iter() })
            .copied()
            .collect();
        let mut head = vec!["y_m".to_string()];
        for n in &names {
            head.push(format!("{n}_se"));
            head.push(format!("{n}_t_over_tau"));
        }
        s += &head.join(",");
        s += "\n";
        for k in 0..nb {
            let mut row = vec![format!("{:.6e}", slab.y0 + (k as f64 + 0.5) * slab.bin)];
            let mut put = |a: Option<crate::stats::Average>| match a {
                Some(a) => {
                    row.push(format!("{:.4e}", a.se));
                    row.push(format!("{:.1}", a.t_over_tau));
                }
                None => {
                    row.push(String::new());
                    row.push(String::new());
                }
            };
            for q in 0..SLAB_ROWS.len() {
                put(sb.average(q * nb + k));
            }
            if with_cg {
                for q in 0..CG_ROWS.len() {
                    put(cb.average(q * nh + k));
                }
            }
            s += &row.join(",");
            s += "\n";
        }
        Some(s)
    }
}

/// "N blocks of M samples ending t0 to t1 s" of a non-empty [`MergingBlocks`].
fn span<A>(b: &MergingBlocks<A>) -> String {
    format!(
        "{} blocks of {} samples ending {:.6} to {:.6} s",
        b.t.len(),
        b.per_block,
        b.t[0],
        b.t[b.t.len() - 1]
    )
}
