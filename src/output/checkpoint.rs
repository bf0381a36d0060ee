//! Checkpoints: the full state of a run in one file, written atomically.
//!
//! Layout (little endian): the magic `GRANLIFT-CKPT\n`, a u32 format version, a u64 length
//! and that many bytes of JSON metadata ([`CheckpointMeta`]: step, scene hash, list
//! bookkeeping, output stream lengths, the runner's accumulators), then the arrays:
//! mobile ids (u32), species (u8), x, v, ω, F, τ, x_ref (3 × f64 each), glued ids, species and
//! centres, then the contact histories as (owner id u32, partner key u32, ξ 3 × f64).
//!
//! Restoring rebuilds the neighbour lists from x_ref in the stored order, which reproduces
//! them exactly, so a resumed run is bit-identical to an uninterrupted one at any step.

use crate::state::{GluedSet, Kin, State};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

const MAGIC: &[u8] = b"GRANLIFT-CKPT\n";
/// Current format version.
pub const VERSION: u32 = 1;

/// Everything of a checkpoint that is not a per-particle array.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CheckpointMeta {
    pub version: u32,
    /// SHA-256 of the scene as run (see [`scene_hash`]).
    pub scene_hash: String,
    pub step: u64,
    pub n: usize,
    pub n_small: usize,
    pub n_glued: usize,
    pub n_history: usize,
    pub rebuilds: u64,
    pub last_build_step: u64,
    /// The rebuild test's lagged common displacement [m].
    pub common: [f64; 3],
    /// The Advected rebuild test's mean-flow profile of the last build.
    #[serde(default)]
    pub advect: Option<crate::systems::broadphase::AdvectProfile>,
    pub spring_force: f64,
    /// Byte length of each append-only output at the time of the checkpoint.
    pub streams: BTreeMap<String, u64>,
    /// The runner's accumulators (profiles, probes, statistics).
    pub observers: serde_json::Value,
    /// Wall time spent before this checkpoint [s].
    pub wall_s: f64,
    /// The periodic image counts (ix, iz) of the mobile particles in storage order, flat
    /// (see [`State::image`]); [`encode`] fills it from the state. Absent in checkpoints
    /// written before it existed: they read as zeros. Observed only (the dump's image flags).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub image: Vec<i32>,
}

/// A loaded checkpoint.
#[derive(Debug, Clone)]
pub struct Checkpoint {
    pub meta: CheckpointMeta,
    pub state: State,
    pub history: Vec<(u32, u32, DVec3)>,
}

/// Errors reading a checkpoint.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("cannot read checkpoint {path}: {err}")]
    Io { path: String, err: std::io::Error },
    #[error("{path} is not a granlift checkpoint (bad magic)")]
    Magic { path: String },
    #[error("{path} has checkpoint format version {found}, this granlift reads version {VERSION}")]
    Version { path: String, found: u32 },
    #[error("checkpoint {path} is truncated or corrupt: {what}")]
    Corrupt { path: String, what: String },
}

/// SHA-256 (hex) of the scene RON with the fields a resume may change blanked: the duration
/// (a finished run may be extended) and the checkpoint interval.
pub fn scene_hash(scene: &crate::scene::Scene) -> String {
    use sha2::{Digest, Sha256};
    let mut s = scene.clone();
    s.time.duration = 0.0;
    s.output.checkpoint_wall_s = 0.0;
    let text = crate::scene::to_ron(&s);
    let h = Sha256::digest(text.as_bytes());
    h.iter().map(|b| format!("{b:02x}")).collect()
}

fn put_v3<'a>(out: &mut Vec<u8>, v: impl IntoIterator<Item = &'a DVec3>) {
    for p in v {
        for c in [p.x, p.y, p.z] {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
}

/// Serialise a checkpoint.
pub fn encode(meta: &CheckpointMeta, st: &State, history: &[(u32, u32, DVec3)]) -> Vec<u8> {
    let mut meta = meta.clone();
    meta.image = (0..st.n())
        .flat_map(|s| {
            let i = st.image.get(s).copied().unwrap_or([0; 3]);
            [i[0], i[2]]
        })
        .collect();
    let json = serde_json::to_vec(&meta).unwrap_or_default();
    let mut out = Vec::with_capacity(json.len() + st.n() * 160 + history.len() * 32 + 64);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    for &i in &st.id {
        out.extend_from_slice(&i.to_le_bytes());
    }
    out.extend_from_slice(&st.species);
    put_v3(&mut out, st.kin.iter().map(|k| &k.x));
    put_v3(&mut out, st.kin.iter().map(|k| &k.v));
    put_v3(&mut out, st.kin.iter().map(|k| &k.w));
    for v in [&st.f, &st.t, &st.x_ref] {
        put_v3(&mut out, v);
    }
    for &i in &st.glued.id {
        out.extend_from_slice(&i.to_le_bytes());
    }
    out.extend_from_slice(&st.glued.species);
    put_v3(&mut out, &st.glued.x);
    for (o, p, x) in history {
        out.extend_from_slice(&o.to_le_bytes());
        out.extend_from_slice(&p.to_le_bytes());
        put_v3(&mut out, std::slice::from_ref(x));
    }
    out
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
    path: &'a str,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], CheckpointError> {
        if self.pos + n > self.b.len() {
            return Err(CheckpointError::Corrupt {
                path: self.path.into(),
                what: format!("needs {} more bytes at offset {}", n, self.pos),
            });
        }
        let s = &self.b[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn u32(&mut self) -> Result<u32, CheckpointError> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().unwrap_or([0; 4]),
        ))
    }
    fn u64(&mut self) -> Result<u64, CheckpointError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().unwrap_or([0; 8]),
        ))
    }
    fn f64(&mut self) -> Result<f64, CheckpointError> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().unwrap_or([0; 8]),
        ))
    }
    fn v3s(&mut self, n: usize) -> Result<Vec<DVec3>, CheckpointError> {
        (0..n)
            .map(|_| Ok(DVec3::new(self.f64()?, self.f64()?, self.f64()?)))
            .collect()
    }
    fn u32s(&mut self, n: usize) -> Result<Vec<u32>, CheckpointError> {
        (0..n).map(|_| self.u32()).collect()
    }
}

/// Parse a checkpoint; `radius_of` gives the radius of a species.
pub fn decode(
    bytes: &[u8],
    path: &str,
    radius_of: &dyn Fn(u8) -> f64,
) -> Result<Checkpoint, CheckpointError> {
    let mut r = Reader {
        b: bytes,
        pos: 0,
        path,
    };
    if r.take(MAGIC.len()).ok() != Some(MAGIC) {
        return Err(CheckpointError::Magic { path: path.into() });
    }
    let version = r.u32()?;
    if version != VERSION {
        return Err(CheckpointError::Version {
            path: path.into(),
            found: version,
        });
    }
    let len = r.u64()? as usize;
    let meta: CheckpointMeta =
        serde_json::from_slice(r.take(len)?).map_err(|e| CheckpointError::Corrupt {
            path: path.into(),
            what: format!("metadata: {e}"),
        })?;
    let n = meta.n;
    let id = r.u32s(n)?;
    let species = r.take(n)?.to_vec();
    let x = r.v3s(n)?;
    let v = r.v3s(n)?;
    let w = r.v3s(n)?;
    let f = r.v3s(n)?;
    let t = r.v3s(n)?;
    let x_ref = r.v3s(n)?;
    let ng = meta.n_glued;
    let gid = r.u32s(ng)?;
    let gsp = r.take(ng)?.to_vec();
    let gx = r.v3s(ng)?;
    let mut history = Vec::with_capacity(meta.n_history);
    for _ in 0..meta.n_history {
        let o = r.u32()?;
        let p = r.u32()?;
        let xi = DVec3::new(r.f64()?, r.f64()?, r.f64()?);
        history.push((o, p, xi));
    }
    if r.pos != bytes.len() {
        return Err(CheckpointError::Corrupt {
            path: path.into(),
            what: format!("{} trailing bytes", bytes.len() - r.pos),
        });
    }
    let mut state = State {
        step: meta.step,
        radius: species.iter().map(|&s| radius_of(s)).collect(),
        id,
        species,
        kin: x
            .into_iter()
            .zip(v)
            .zip(w)
            .map(|((x, v), w)| Kin { x, v, w })
            .collect(),
        f,
        t,
        x_ref,
        n_small: meta.n_small,
        glued: GluedSet {
            id: gid,
            radius: gsp.iter().map(|&s| radius_of(s)).collect(),
            species: gsp,
            x: gx,
        },
        slot_of_id: vec![],
        image: if meta.image.len() == 2 * n {
            meta.image.chunks(2).map(|c| [c[0], 0, c[1]]).collect()
        } else {
            vec![[0; 3]; n]
        },
    };
    state.update_slots();
    Ok(Checkpoint {
        meta,
        state,
        history,
    })
}

/// Read a checkpoint file.
pub fn read(
    path: &std::path::Path,
    radius_of: &dyn Fn(u8) -> f64,
) -> Result<Checkpoint, CheckpointError> {
    let p = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|err| CheckpointError::Io {
        path: p.clone(),
        err,
    })?;
    decode(&bytes, &p, radius_of)
}

/// The checkpoint file a `--from`-style argument names: `DIR/checkpoint.bin` for a run
/// folder, the path itself otherwise.
pub fn path_of(from: &std::path::Path) -> std::path::PathBuf {
    if from.is_dir() {
        from.join("checkpoint.bin")
    } else {
        from.to_path_buf()
    }
}

/// Read a checkpoint of `scene` (radii from its species table).
pub fn read_for(
    path: &std::path::Path,
    scene: &crate::scene::Scene,
) -> Result<Checkpoint, CheckpointError> {
    let model = crate::scene::resolve(scene);
    let radius = |s: u8| {
        model
            .species
            .get(s as usize)
            .map(|p| p.radius)
            .unwrap_or(0.0)
    };
    read(path, &radius)
}
