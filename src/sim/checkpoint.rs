//! Checkpoints: the full state of a run in one file, written atomically.
//!
//! Layout (little endian), format 2: the magic `GRANLIFT-CKPT\n` (14 bytes), a u32 format
//! version, a u64 length and that many bytes of JSON metadata ([`CheckpointMeta`]: step,
//! scene hash, list bookkeeping, output stream lengths, the runner's accumulators), then the
//! arrays: mobile ids (u32), species (u8), x, v, ω, F, τ, x_ref (3 × f64 each), glued ids,
//! species and centres, then the contact histories as (owner id u32, partner key u32,
//! ξ 3 × f64), then as many rolling displacements ξ_r the same way (`n_roll_history`, zero
//! and absent from the metadata without a rolling model with history, so that such a
//! checkpoint has the same bytes as before it existed), and last the 32-byte SHA-256 of
//! every byte before it. The metadata stays at
//! byte 26 in every format, so a tool can read the step of a checkpoint without this code.
//!
//! Reading checks, in this order, and each failure is a [`CheckpointError`] naming the file,
//! what is wrong and what to do: the magic (not a checkpoint), the version (see the policy),
//! the checksum (a truncated file is told apart from a corrupt one by comparing its length
//! with the length its metadata implies), then the structure (lengths, trailing bytes).
//!
//! Policy for formats:
//! - format 2 (this binary writes it): checksummed; read. Since 2026-12-25 a format-2 file
//!   of a scene with a rolling model with history also holds `n_roll_history` rolling
//!   displacements; a binary from before refuses it ("bytes follow the last contact
//!   history"), as it refuses the scene itself (it has no `Sds` model).
//! - format 1 (granlift 0.1.0 before checksums; its header already said version 1, so it is
//!   the "unversioned" format of the docs): the same layout without the checksum; read, and
//!   reported as "format 1 (no checksum)" so the caller can say that its integrity is
//!   unchecked. Its truncation is still detected by the structure checks.
//! - any other version (a newer granlift, or garbage): refused, naming the version found and
//!   the versions this binary reads ([`READS`]); nothing is guessed.
//!
//! Restoring rebuilds the neighbour lists from x_ref in the stored order, which reproduces
//! them exactly, so a resumed run is bit-identical to an uninterrupted one at any step.

use crate::state::{GluedSet, Kin, State};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

const MAGIC: &[u8] = b"GRANLIFT-CKPT\n";

/// A stored contact history: (owner id, partner key, value).
pub type Entry = (u32, u32, DVec3);
/// The format version this binary writes.
pub const VERSION: u32 = 2;
/// The format versions this binary reads.
pub const READS: [u32; 2] = [1, 2];
/// Bytes of the checksum trailer (SHA-256) of format 2.
const SUM_LEN: usize = 32;
/// Bytes of the fixed header: magic, version, metadata length.
const HEAD_LEN: usize = 14 + 4 + 8;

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
    /// Rolling displacements stored after the histories.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub n_roll_history: usize,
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
    pub roll_history: Vec<(u32, u32, DVec3)>,
    /// The format version it was read from (see the module's policy).
    pub format: u32,
}

/// Errors reading a checkpoint.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("cannot read checkpoint {path}: {err}")]
    Io { path: String, err: std::io::Error },
    #[error(
        "{path} is not a granlift checkpoint (it does not start with the checkpoint magic); \
         give a run folder or the checkpoint.bin a run wrote"
    )]
    Magic { path: String },
    #[error(
        "checkpoint {path} was written in checkpoint format {found}, which this granlift \
         ({}) does not read: it reads formats {}. Use the granlift that wrote it \
         (a newer one, if {found} > {VERSION}), or start afresh (`granlift run SCENE --force`).",
        env!("CARGO_PKG_VERSION"),
        READS.map(|v| v.to_string()).join(" and ")
    )]
    Version { path: String, found: u32 },
    #[error(
        "checkpoint {path} is truncated: it has {found} bytes, a complete one with its \
         metadata has {expected}. It cannot be resumed; start afresh (`granlift run SCENE \
         --force`), or restore the file from a copy."
    )]
    Truncated {
        path: String,
        found: usize,
        expected: usize,
    },
    #[error(
        "checkpoint {path} is corrupt: {what}. It cannot be resumed; start afresh \
         (`granlift run SCENE --force`), or restore the file from a copy."
    )]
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

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// Serialise a checkpoint with its contact histories (no rolling displacements: [`encode_all`]).
pub fn encode(meta: &CheckpointMeta, st: &State, history: &[Entry]) -> Vec<u8> {
    encode_all(meta, st, history, &[])
}

/// Serialise a checkpoint with its contact histories and rolling displacements (`roll`;
/// `meta.n_roll_history` is set to their count).
pub fn encode_all(meta: &CheckpointMeta, st: &State, history: &[Entry], roll: &[Entry]) -> Vec<u8> {
    let mut meta = meta.clone();
    // the count the reader trusts is that of the entries written
    meta.n_roll_history = roll.len();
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
    for (o, p, x) in history.iter().chain(roll) {
        out.extend_from_slice(&o.to_le_bytes());
        out.extend_from_slice(&p.to_le_bytes());
        put_v3(&mut out, std::slice::from_ref(x));
    }
    let sum = sha256(&out);
    out.extend_from_slice(&sum);
    out
}

fn sha256(b: &[u8]) -> [u8; SUM_LEN] {
    use sha2::{Digest, Sha256};
    Sha256::digest(b).into()
}

/// The byte length of a complete format-`version` checkpoint with this metadata (of
/// `meta_len` bytes): header, metadata, arrays, checksum.
fn expected_len(version: u32, meta_len: usize, m: &CheckpointMeta) -> usize {
    let per_mobile = 4 + 1 + 6 * 24;
    let per_glued = 4 + 1 + 24;
    let per_history = 4 + 4 + 24;
    let sum = if version >= 2 { SUM_LEN } else { 0 };
    HEAD_LEN
        + meta_len
        + m.n.saturating_mul(per_mobile)
        + m.n_glued.saturating_mul(per_glued)
        + (m.n_history.saturating_add(m.n_roll_history)).saturating_mul(per_history)
        + sum
}

/// The format version of a checkpoint's bytes, after its magic (`None`: not a checkpoint).
pub fn format_of(bytes: &[u8]) -> Option<u32> {
    if bytes.len() < MAGIC.len() + 4 || &bytes[..MAGIC.len()] != MAGIC {
        return None;
    }
    let v = &bytes[MAGIC.len()..MAGIC.len() + 4];
    Some(u32::from_le_bytes([v[0], v[1], v[2], v[3]]))
}

/// How a format is named in messages.
pub fn format_name(version: u32) -> String {
    match version {
        1 => "format 1 (no checksum)".into(),
        v => format!("format {v}"),
    }
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
    path: &'a str,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], CheckpointError> {
        if self.pos.checked_add(n).is_none_or(|e| e > self.b.len()) {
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
    let Some(version) = format_of(bytes) else {
        // a prefix of the header (an empty file included) is a cut checkpoint, not a stranger
        let head = &bytes[..bytes.len().min(MAGIC.len())];
        if bytes.len() < MAGIC.len() + 4 && MAGIC.starts_with(head) {
            return Err(CheckpointError::Truncated {
                path: path.into(),
                found: bytes.len(),
                expected: HEAD_LEN,
            });
        }
        return Err(CheckpointError::Magic { path: path.into() });
    };
    if !READS.contains(&version) {
        return Err(CheckpointError::Version {
            path: path.into(),
            found: version,
        });
    }
    r.pos = MAGIC.len() + 4;
    // the metadata as far as it can be read: it says how long the file should be, which
    // tells a truncated file from a corrupt one
    let len = r.u64().map_err(|_| CheckpointError::Truncated {
        path: path.into(),
        found: bytes.len(),
        expected: HEAD_LEN,
    })?;
    let len = usize::try_from(len).unwrap_or(usize::MAX);
    let meta_bytes = bytes.get(HEAD_LEN..HEAD_LEN.saturating_add(len));
    let meta: Option<CheckpointMeta> = meta_bytes.and_then(|b| serde_json::from_slice(b).ok());
    let truncated = |m: &CheckpointMeta| {
        let expected = expected_len(version, len, m);
        (bytes.len() < expected).then(|| CheckpointError::Truncated {
            path: path.into(),
            found: bytes.len(),
            expected,
        })
    };
    let mut end = bytes.len();
    if version >= 2 {
        let ok = bytes.len() >= HEAD_LEN + SUM_LEN && {
            let (body, sum) = bytes.split_at(bytes.len() - SUM_LEN);
            sha256(body)[..] == sum[..]
        };
        if !ok {
            if let Some(e) = meta.as_ref().and_then(truncated) {
                return Err(e);
            }
            return Err(CheckpointError::Corrupt {
                path: path.into(),
                what: "its SHA-256 checksum does not match its contents (bytes were changed)"
                    .into(),
            });
        }
        end -= SUM_LEN;
    }
    let Some(meta) = meta else {
        return Err(match meta_bytes {
            None => CheckpointError::Truncated {
                path: path.into(),
                found: bytes.len(),
                expected: HEAD_LEN.saturating_add(len),
            },
            Some(b) => CheckpointError::Corrupt {
                path: path.into(),
                what: format!(
                    "its metadata is not valid: {}",
                    serde_json::from_slice::<CheckpointMeta>(b)
                        .err()
                        .map(|e| e.to_string())
                        .unwrap_or_default()
                ),
            },
        });
    };
    if let Some(e) = truncated(&meta) {
        return Err(e);
    }
    let bytes = &bytes[..end];
    r.b = bytes;
    r.pos = HEAD_LEN + len;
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
    let mut entries = |n: usize| -> Result<Vec<Entry>, CheckpointError> {
        (0..n)
            .map(|_| Ok((r.u32()?, r.u32()?, DVec3::new(r.f64()?, r.f64()?, r.f64()?))))
            .collect()
    };
    let history = entries(meta.n_history)?;
    let roll_history = entries(meta.n_roll_history)?;
    if r.pos != bytes.len() {
        return Err(CheckpointError::Corrupt {
            path: path.into(),
            what: format!(
                "{} bytes follow the last contact history",
                bytes.len() - r.pos
            ),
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
        roll_history,
        format: version,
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

#[cfg(test)]
#[path = "checkpoint_tests.rs"]
mod tests;
