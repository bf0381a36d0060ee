//! `granlift bench BIG_SCENE --tile-from RUN`: a developed flow for a wide scene, made by
//! replicating a smaller run's state `n_x × n_z` times in the periodic x–z plane.
//!
//! Developing a 1M-particle chute from its packing takes hours on two cores; a periodic flow
//! tiled side by side is the same flow (every tile's neighbours are the images it already
//! saw), so the scaling scenes are benchmarked on exactly the dense state of the chute25 run.
//! The tiled scene is the big scene with its bed and rough base replaced by the tiled
//! particles (explicit `particles` and `glued`, the base's plate kept as a wall) and no
//! settling phase. Contact histories are not carried over (they rebuild within a contact
//! time, well inside the untimed warm-up the bench should be given). The run folder's
//! `scene.ron` gives the source scene; the big box must be an integer multiple of its box and
//! the same species must exist in both.

use crate::scene::schema::{Facing, Glued, Particle, Scene, Wall};
use crate::sim::checkpoint;
use crate::state::wrap_point;
use std::path::Path;

/// The tiled scene (see the module doc). `from` is a run folder or its `checkpoint.bin`.
pub fn tiled_scene(target: &Scene, from: &Path) -> Result<Scene, String> {
    let ck_path = checkpoint::path_of(from);
    let dir = ck_path.parent().unwrap_or(Path::new("."));
    let src_path = dir.join("scene.ron");
    // the recorded scene of a finished run, parsed but not validated again: a run shortened
    // with `--duration` records averaging windows that start after its end, which a scene
    // file may not have, and only the geometry is used here
    let src = std::fs::read_to_string(&src_path)
        .map_err(|e| e.to_string())
        .and_then(|text| {
            crate::scene::load::parse(&crate::scene::SceneSource {
                path: src_path.clone(),
                text,
            })
            .map_err(|e| e.to_string())
        })
        .map_err(|e| {
            format!(
                "--tile-from needs the source run's scene.ron ({}): {e}",
                src_path.display()
            )
        })?;
    if src.intruder.is_some() {
        return Err(
            "--tile-from: the source run has an intruder; tile an intruder-free flow".into(),
        );
    }
    let factor = |big: f64, small: f64, axis: &str| -> Result<usize, String> {
        let f = big / small;
        let n = f.round();
        if n < 1.0 || (f - n).abs() > 1e-9 * n {
            return Err(format!(
                "--tile-from: the scene's l{axis} = {big} m is not an integer multiple of the source's {small} m"
            ));
        }
        Ok(n as usize)
    };
    let nx = factor(target.domain.lx, src.domain.lx, "x")?;
    let nz = factor(target.domain.lz, src.domain.lz, "z")?;
    let ck = checkpoint::read_for(&ck_path, &src).map_err(|e| e.to_string())?;
    let name = |s: u8| -> Result<String, String> {
        let n = src
            .species
            .get(s as usize)
            .map(|p| p.name.clone())
            .ok_or_else(|| format!("--tile-from: species {s} not in the source scene"))?;
        if !target.species.iter().any(|p| p.name == n) {
            return Err(format!(
                "--tile-from: the source species \"{n}\" is not in the scene"
            ));
        }
        Ok(n)
    };
    let (lx, lz) = (src.domain.lx, src.domain.lz);
    let st = &ck.state;
    let mut particles = Vec::with_capacity(st.n() * nx * nz);
    let mut glued = Vec::with_capacity(st.glued.len() * nx * nz);
    let t3 = |v: glam::DVec3| (v.x, v.y, v.z);
    for i in 0..nx {
        for k in 0..nz {
            let off = glam::DVec3::new(i as f64 * lx, 0.0, k as f64 * lz);
            for a in 0..st.n() {
                particles.push(Particle {
                    species: name(st.species[a])?,
                    position: t3(wrap_point(st.kin[a].x, lx, lz) + off),
                    velocity: t3(st.kin[a].v),
                    omega: t3(st.kin[a].w),
                });
            }
            for g in 0..st.glued.len() {
                glued.push(Glued {
                    species: name(st.glued.species[g])?,
                    position: t3(wrap_point(st.glued.x[g], lx, lz) + off),
                });
            }
        }
    }
    let mut out = target.clone();
    out.name = format!("{} (tiled {nx}x{nz} from {})", target.name, src.name);
    out.bed = None;
    out.intruder = None;
    out.particles = particles;
    out.glued = glued;
    out.walls = src.walls.clone();
    if let Some(b) = &src.base {
        out.walls.push(Wall {
            y: b.plate_y,
            facing: Facing::Up,
        });
    }
    out.base = None;
    out.time.settle = None;
    Ok(out)
}
