//! Starting a run: a fresh run (from the scene's packing, or `--from` the final state of
//! another run, time continuing from it), refused in a folder that holds a run unless
//! `--force`; or a resume from the checkpoint in the output folder, refused when the scene
//! differs from the one it was written with (only `time.duration` and
//! `output.checkpoint_wall_s` may change). A resume reopens the append-only outputs cut
//! back to their checkpointed lengths, so that the resumed run is bit-identical to an
//! uninterrupted one.

use super::observers::{create_streams, reopen_streams};
use super::{Observers, RunError, RunOptions, Streams, io};
use crate::output::atomic::write_atomic;
use crate::output::run_folder;
use crate::scene::schema::Scene;
use crate::scene::to_ron;
use crate::sim::Sim;
use crate::sim::checkpoint::{self, scene_hash};
use std::path::Path;

/// A fresh run's folder: refused when it holds a run, unless `--force`, which removes
/// granlift's outputs there (and only those) first.
pub(super) fn clear_for_fresh_run(scene_path: &Path, opts: &RunOptions) -> Result<(), RunError> {
    let markers = run_folder::run_markers(&opts.out);
    if !opts.force {
        if markers.is_empty() {
            return Ok(());
        }
        return Err(RunError::Occupied(run_folder::refusal(
            &opts.out, &markers, scene_path,
        )));
    }
    if let Some(from) = &opts.from {
        let ck = checkpoint::path_of(from);
        let inside = |p: &Path| std::fs::canonicalize(p).ok();
        if inside(&ck).is_some()
            && inside(ck.parent().unwrap_or(Path::new("."))) == inside(&opts.out)
        {
            return Err(RunError::Occupied(format!(
                "--from {} is the checkpoint of the output folder {}, which --force would delete; \
                 copy it elsewhere first or write the new run into another --out folder",
                from.display(),
                opts.out.display()
            )));
        }
    }
    run_folder::clear(&opts.out).map_err(io("removing the old outputs (--force)"))?;
    Ok(())
}

pub(super) fn fresh(
    scene: &Scene,
    opts: &RunOptions,
) -> Result<(Sim, Observers, Streams), RunError> {
    write_atomic(&opts.out.join("scene.ron"), to_ron(scene).as_bytes())
        .map_err(io("writing scene.ron"))?;
    let _ = std::fs::remove_file(opts.out.join("checkpoint.bin"));
    let sim = match &opts.from {
        None => Sim::new(scene.clone())?,
        Some(from) => {
            let ck = checkpoint::read_for(&checkpoint::path_of(from), scene)?;
            Sim::warm_start(scene.clone(), &ck)?
        }
    };
    // (thermo.csv's first row is the initial state, step 0)
    let streams = create_streams(scene, &sim, opts)?;
    Ok((sim, Observers::default(), streams))
}

pub(super) fn resume(
    scene: &Scene,
    opts: &RunOptions,
) -> Result<(Sim, Observers, Streams), RunError> {
    let path = opts.out.join("checkpoint.bin");
    if !path.exists() {
        return Err(RunError::Refused(format!(
            "cannot resume: {} does not exist (run without --resume to start afresh)",
            path.display()
        )));
    }
    let ck = checkpoint::read_for(&path, scene)?;
    if ck.format != checkpoint::VERSION && !opts.quiet {
        eprintln!(
            "note: {} is in checkpoint {}: read without an integrity check; the next \
             checkpoint is written in format {}",
            path.display(),
            checkpoint::format_name(ck.format),
            checkpoint::VERSION
        );
    }
    let hash = scene_hash(scene);
    if ck.meta.scene_hash != hash {
        let old = std::fs::read_to_string(opts.out.join("scene.ron")).unwrap_or_default();
        let diff = crate::app::scene_diff::differences(&old, &to_ron(scene));
        return Err(RunError::Refused(format!(
            "cannot resume: the scene differs from the one the checkpoint was written with ({}).\n\
             Only `time.duration` and `output.checkpoint_wall_s` may change on resume; run the changed scene into a new --out folder.",
            if diff.is_empty() {
                "hash mismatch".to_string()
            } else {
                format!("changed: {}", diff.join(", "))
            }
        )));
    }
    let sim = Sim::from_checkpoint(scene.clone(), &ck)?;
    // the accumulators are part of the run's results: a checkpoint whose accumulators do not
    // read back is refused, never resumed with empty ones (which would silently drop every
    // profile and probe sample before it)
    let obs: Observers = serde_json::from_value(ck.meta.observers.clone()).map_err(|e| {
        RunError::Refused(format!(
            "cannot resume: the observers' accumulators in {} do not read back ({e}); the checkpoint was written by another granlift or is damaged",
            opts.out.join("checkpoint.bin").display()
        ))
    })?;
    let len = |k: &str| ck.meta.streams.get(k).copied().unwrap_or(0);
    let streams = reopen_streams(scene, &sim, opts, &len)?;
    write_atomic(&opts.out.join("scene.ron"), to_ron(scene).as_bytes())
        .map_err(io("writing scene.ron"))?;
    Ok((sim, obs, streams))
}
