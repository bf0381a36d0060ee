//! Writing the checkpoint: the state, the contact histories, the list criterion's state,
//! the lengths of the append-only outputs (cut back to them on resume) and the observers'
//! accumulators, written atomically; then the files that are derived from the accumulators
//! (`profiles.csv`, the probe files), so that the folder is consistent with its checkpoint.

use super::profiles::write_profiles;
use super::{RunError, Runner, io};
use crate::output::atomic::write_atomic;
use crate::sim::checkpoint::{self, CheckpointMeta, scene_hash};

impl Runner<'_> {
    pub(super) fn checkpoint(&mut self, wall_session: f64) -> Result<(), RunError> {
        let streams = self.streams.lengths().map_err(io("syncing outputs"))?;
        let history = self.sim.lists.export_history(&self.sim.state);
        let roll = self.sim.lists.export_roll_history(&self.sim.state);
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
            n_roll_history: roll.len(),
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
        let bytes = checkpoint::encode_all(&meta, &self.sim.state, &history, &roll);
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
        if let Some(s) = self.profiles_se_csv() {
            write_atomic(&self.opts.out.join("profiles_se.csv"), s.as_bytes())
                .map_err(io("writing profiles_se.csv"))?;
        }
        if !self.obs.phi_i.is_empty() {
            let mut s = format!(
                "# granlift {} phi_i.csv of scene {}: the intruders' solid fraction phi_I = V_I / (radical Voronoi cell volume), van der Vaart Eq. (6), at every 4th point-probe sample\n# {}\n",
                env!("CARGO_PKG_VERSION"),
                self.scene.name,
                crate::output::provenance::Provenance::current().header_line()
            );
            s += &format!(
                "# columns: t_s [s]; phi_i: the mean over the {} intruder(s)\nt_s,phi_i\n",
                self.sim.tethers.len()
            );
            for [t, p] in &self.obs.phi_i {
                s += &format!("{t:.10e},{p:.8e}\n");
            }
            write_atomic(&self.opts.out.join("phi_i.csv"), s.as_bytes())
                .map_err(io("writing phi_i.csv"))?;
        }
        Ok(())
    }
}
