//! The probe systems of a run: CG profiles, the point probe (intruder or reference) and the
//! w study. Each exists only if the scene configures it; each samples at its own cadence
//! from its own start time, on steps whose force evaluation recorded the contacts.

use crate::output::atomic::write_atomic;
use crate::output::provenance::Provenance;
use crate::probe::cg_profiles::{CgProfiles, CgSums, plane_grid};
use crate::probe::frame::frame_of;
use crate::probe::point::{PointProbe, histogram};
use crate::probe::slab::SlabAccumulator;
use crate::scene::schema::Scene;
use crate::sim::Sim;
use crate::state::wrap_point;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Cadences and start steps of the probes of a scene.
#[derive(Debug, Clone, Default)]
pub struct ProbeConfig {
    pub cg: Option<(u64, u64, f64, usize)>,
    pub point: Option<(u64, u64)>,
    pub wstudy: Option<(u64, u64)>,
}

impl ProbeConfig {
    /// From a scene whose defaults are filled in.
    pub fn of(scene: &Scene, dt: f64) -> ProbeConfig {
        let step = |t: Option<f64>| (t.unwrap_or(0.5 * scene.time.duration) / dt).round() as u64;
        let d = crate::scene::resolve(scene).d_ref;
        ProbeConfig {
            cg: scene
                .probes
                .profiles
                .as_ref()
                .map(|p| (p.every, step(p.start), p.w.unwrap_or(d), p.centres)),
            point: scene
                .probes
                .point
                .as_ref()
                .map(|p| (p.every, step(p.start))),
            wstudy: scene
                .probes
                .w_study
                .as_ref()
                .map(|p| (p.every, step(p.start))),
        }
    }

    /// The steps at which some probe samples (each probe every `every` steps from its start;
    /// the force evaluation of those steps must record the contacts): `None` without probes.
    /// What the runner declares for its probe observer.
    pub fn cadence(&self) -> Option<crate::sim::schedule::Cadence> {
        let v: Vec<crate::sim::schedule::Cadence> =
            [self.cg.map(|c| (c.0, c.1)), self.point, self.wstudy]
                .into_iter()
                .flatten()
                .map(|(every, from)| crate::sim::schedule::Cadence::Every { every, from })
                .collect();
        (!v.is_empty()).then_some(crate::sim::schedule::Cadence::Any(v))
    }
}

/// The w study accumulator: one set of sums per CG radius at one height.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct WStudyAcc {
    pub y: f64,
    pub w: Vec<f64>,
    pub centres: usize,
    pub sums: Vec<CgSums>,
    pub samples: u64,
}

/// The probes' accumulated data (carried by checkpoints).
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct ProbeSet {
    pub cg: Option<CgProfiles>,
    pub point: Option<PointProbe>,
    pub wstudy: Option<WStudyAcc>,
}

impl ProbeSet {
    /// Sample the probes due at this step; `slab` gives the height grid of the CG profiles.
    pub fn observe(
        &mut self,
        cfg: &ProbeConfig,
        scene: &Scene,
        sim: &Sim,
        slab: Option<&SlabAccumulator>,
    ) {
        let step = sim.state.step;
        let frame = frame_of(sim);
        let t = sim.time();
        let d_p = sim.model.d_ref;
        if let Some((every, start, w, centres)) = cfg.cg
            && step >= start
            && step.is_multiple_of(every)
            && let Some(slab) = slab
        {
            let cg = self.cg.get_or_insert_with(|| {
                let heights = (0..slab.n_half / 2)
                    .map(|k| slab.y0 + (k as f64 + 0.5) * slab.bin)
                    .collect();
                CgProfiles::new(w, heights, centres)
            });
            cg.sample(&frame, t);
        }
        if let (Some((every, start)), Some(p)) = (cfg.point, scene.probes.point.as_ref())
            && step >= start
            && step.is_multiple_of(every)
        {
            let probe = self.point.get_or_insert_with(|| {
                match &scene.intruder {
                    Some(i) => PointProbe::new(&[i.diameter], d_p, i.y0, 1),
                    None => PointProbe::new(&p.reference_diameters, d_p, p.y.unwrap_or(0.1), 4),
                }
                .with(&p.w_scan, p.reading)
            });
            // every tethered intruder (one, or a lattice's); none in a reference run
            let at: Vec<(glam::DVec3, u32)> = sim
                .tethers
                .iter()
                .map(|t| {
                    let s = sim.state.slot_of_id[t.id as usize] as usize;
                    (
                        wrap_point(sim.state.kin[s].x, sim.model.lx, sim.model.lz),
                        sim.state.id[s],
                    )
                })
                .collect();
            probe.sample(&frame, t, (!at.is_empty()).then_some(&at[..]));
        }
        if let (Some((every, start)), Some(ws)) = (cfg.wstudy, scene.probes.w_study.as_ref())
            && step >= start
            && step.is_multiple_of(every)
        {
            let acc = self.wstudy.get_or_insert_with(|| WStudyAcc {
                y: ws.y,
                w: ws.w_d.iter().map(|x| x * d_p).collect(),
                centres: ws.centres,
                sums: vec![CgSums::default(); ws.w_d.len()],
                samples: 0,
            });
            for (k, &w) in acc.w.iter().enumerate() {
                for c in plane_grid(acc.centres, frame.lx, frame.lz, acc.y) {
                    acc.sums[k].add(&frame.at(c, w));
                }
            }
            acc.samples += 1;
        }
    }

    /// Write `probe.csv`, `probe_histogram.csv` and `w_study.csv` (atomically).
    pub fn write(&self, dir: &Path, scene: &Scene, hist_bin: f64) -> std::io::Result<()> {
        if let Some(p) = &self.point {
            let s = p.csv(&scene.name, scene.intruder.is_some());
            write_atomic(&dir.join("probe.csv"), s.as_bytes())?;
            let mut h = format!(
                "# granlift {} histogram of the point-probe pressure (Fig. 11), bin {hist_bin} Pa\n# {}\n",
                env!("CARGO_PKG_VERSION"),
                Provenance::current().header_line()
            );
            h += "# columns: d_i_m, p_lo_pa (bin lower edge), count; a comment line per d_I gives mean and modal P\n";
            h += "d_i_m,p_lo_pa,count\n";
            for ch in &p.channels {
                let (edges, counts, modal) = histogram(&ch.p, hist_bin);
                h += &format!(
                    "# d_i {:e} m: {} samples, mean P {:.2} Pa, modal P {:.2} Pa\n",
                    ch.d_i,
                    ch.p.len(),
                    ch.mean_p(),
                    modal
                );
                for (e, c) in edges.iter().zip(&counts) {
                    h += &format!("{:e},{:.4e},{c}\n", ch.d_i, e);
                }
            }
            write_atomic(&dir.join("probe_histogram.csv"), h.as_bytes())?;
        }
        if let Some(acc) = &self.wstudy {
            let mut s = format!(
                "# granlift {} w study (Fig. 3) at y = {} m, {} samples x {} centres\n# {}\n",
                env!("CARGO_PKG_VERSION"),
                acc.y,
                acc.samples,
                acc.centres * acc.centres,
                Provenance::current().header_line()
            );
            s += "# columns: w_m, syy_pa (CG, compression positive), temperature_j, phi\n";
            s += "w_m,syy_pa,temperature_j,phi\n";
            for (k, w) in acc.w.iter().enumerate() {
                let st = acc.sums[k].mean_stress();
                s += &format!(
                    "{:e},{:.6e},{:.6e},{:.6e}\n",
                    w,
                    st[1][1],
                    acc.sums[k].mean_temperature(),
                    acc.sums[k].mean_phi()
                );
            }
            write_atomic(&dir.join("w_study.csv"), s.as_bytes())?;
        }
        Ok(())
    }
}
