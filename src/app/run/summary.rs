//! `summary.json`: the figures of a run (particles, steps, wall time and throughput, the
//! flow height and bulk solid fraction, the tether's mean spring force and lift over weight,
//! the CG probes' I_θ, P at y0 and shear rates, the point probe's channels, the timers).
//!
//! The lift over weight along y: F_lift = −(F_s + F_g) with F_g = −m g_y, so
//! F_lift / (m|g_y|) = (m|g_y| − ⟨F_s⟩) / (m|g_y|).

use super::{Runner, base_floor};
use crate::output::provenance::Provenance;
use crate::output::summary::{Summary, TetherSummary};
use crate::probe::cg_profiles::interpolate;
use crate::probe::slab::surface_and_bulk;
use std::collections::BTreeMap;

impl Runner<'_> {
    pub(super) fn summary(&self, session_wall: f64, session_steps: u64) -> Summary {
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
        let y0 = self.probe_height();
        if let (Some(cg), Some((h_c, phi))) = (&self.obs.probes.cg, hb) {
            let rows = cg.rows(d_p, rho);
            let b = self.bagnold(h_c, phi);
            if let Some((i, rms)) = b.fit(&rows) {
                m.insert("I_theta".into(), json!(i));
                m.insert("bagnold_fit_rms_m_s".into(), json!(rms));
            }
            if let Some(p) = interpolate(&rows, y0, |r| r.p) {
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
                if let Some(g) = interpolate(&rows, floor + nd * d_p, |r| r.gamma_dot) {
                    rates.insert(format!("{nd}_d_p"), json!(g));
                }
            }
            m.insert("shear_rate_per_s".into(), serde_json::Value::Object(rates));
            m.insert("cg_w_m".into(), json!(cg.w));
        }
        let se = self.bulk_se();
        if !se.is_empty() {
            // the bulk figures' block averages (`bulk_blocks.rs`): value, SE, τ, T
            m.insert("bulk_se".into(), serde_json::Value::Object(se));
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
