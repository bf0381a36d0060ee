//! A run folder's own files: which files mark a folder as holding a run (so `granlift run`
//! refuses to write into it without `--force` or `--resume`), and which files granlift
//! writes there (what `--force` removes before a fresh run; nothing else is touched, so a
//! user's own notes, scripts or a sweep's `input.ron` stay).
//!
//! The list is the single place that knows them: a new output file must be added here (and
//! to docs/outputs.md), or `--force` would leave a stale copy beside the new results.

use std::path::{Path, PathBuf};

/// Files whose presence means the folder holds a run (finished, interrupted or failed).
pub const MARKERS: [&str; 3] = ["summary.json", "thermo.csv", "checkpoint.bin"];

/// Every file `run`, `lift`, `plot` and a sweep task (`done.json`) write into a run folder, by exact name (a sweep
/// folder's own files, `sweep.csv`, `lift_*.json` and Figs. 6-13, are not a run's).
pub const OUTPUTS: [&str; 24] = [
    "scene.ron",
    "checkpoint.bin",
    "summary.json",
    "thermo.csv",
    "tether.csv",
    "profiles.csv",
    "probe.csv",
    "probe_histogram.csv",
    "w_study.csv",
    "dump.lammpstrj",
    "frames.pvd",
    "diagnosis.txt",
    "contacts.dump",
    "contacts_columns.txt",
    "done.json",
    "lift.json",
    "fig5a_pressure.svg",
    "fig5b_solid_fraction.svg",
    "fig5c_temperature.svg",
    "fig5d_velocity.svg",
    "fig3a_syy_vs_w.svg",
    "fig3b_temperature_vs_w.svg",
    "steady.csv",
    "fig_steady_ux.svg",
];

/// Whether `name` is a file granlift writes by pattern: the Fig. 11 histograms
/// (`fig11_pressure_histogram_d<d_I>.svg`) and the temporary file of an atomic write that a
/// crash left (`.<output>.tmp.<pid>`).
fn is_pattern_output(name: &str) -> bool {
    if name.starts_with("fig11_pressure_histogram_d") && name.ends_with(".svg") {
        return true;
    }
    name.strip_prefix('.')
        .and_then(|r| r.rsplit_once(".tmp."))
        .is_some_and(|(target, pid)| {
            OUTPUTS.contains(&target) && !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit())
        })
}

/// The VTK frames: `frames/frame_<9 digits>.vtu`.
fn is_frame(name: &str) -> bool {
    name.strip_prefix("frame_")
        .and_then(|r| r.strip_suffix(".vtu"))
        .is_some_and(|d| d.len() == 9 && d.bytes().all(|b| b.is_ascii_digit()))
}

/// The markers present in `dir` (empty: no run there).
pub fn run_markers(dir: &Path) -> Vec<&'static str> {
    MARKERS
        .into_iter()
        .filter(|m| dir.join(m).is_file())
        .collect()
}

/// The message of a refused `run`: what is in the folder and the two ways out.
pub fn refusal(dir: &Path, markers: &[&str], scene: &Path) -> String {
    format!(
        "{} already holds a run ({} in it); granlift does not overwrite it.\n\
         - to continue that run: granlift run {} --resume --out {}\n\
         - to replace it (its outputs are deleted, other files kept): granlift run {} --force --out {}\n\
         or choose another folder with --out.",
        dir.display(),
        markers.join(", "),
        scene.display(),
        dir.display(),
        scene.display(),
        dir.display()
    )
}

/// Remove every file granlift writes in `dir` (see [`OUTPUTS`], the patterns and the
/// frames), and `frames/` when that leaves it empty; returns the removed paths.
pub fn clear(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut removed = vec![];
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Ok(removed);
    };
    for e in rd {
        let e = e?;
        let name = e.file_name().to_string_lossy().to_string();
        if (OUTPUTS.contains(&name.as_str()) || is_pattern_output(&name)) && e.path().is_file() {
            std::fs::remove_file(e.path())?;
            removed.push(e.path());
        }
    }
    let frames = dir.join("frames");
    if let Ok(rd) = std::fs::read_dir(&frames) {
        for e in rd {
            let e = e?;
            let name = e.file_name().to_string_lossy().to_string();
            if (is_frame(&name) || name.starts_with(".frame_")) && e.path().is_file() {
                std::fs::remove_file(e.path())?;
                removed.push(e.path());
            }
        }
        // only if now empty: a user's file in frames/ keeps the folder
        let _ = std::fs::remove_dir(&frames);
    }
    removed.sort();
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clear_removes_granlift_outputs_and_keeps_the_rest() {
        let d = std::env::temp_dir().join(format!("granlift-runfolder-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("frames")).unwrap();
        let ours = [
            "summary.json",
            "thermo.csv",
            "checkpoint.bin",
            "fig5a_pressure.svg",
            "fig11_pressure_histogram_d0.0050.svg",
            ".checkpoint.bin.tmp.4242",
            "frames/frame_000002500.vtu",
        ];
        let theirs = ["input.ron", "notes.txt", "fig_mine.svg", "frames/keep.txt"];
        for f in ours.iter().chain(&theirs) {
            std::fs::write(d.join(f), "x").unwrap();
        }
        assert_eq!(run_markers(&d).len(), 3);
        let removed = clear(&d).unwrap();
        assert_eq!(removed.len(), ours.len());
        for f in ours {
            assert!(!d.join(f).exists(), "{f} removed");
        }
        for f in theirs {
            assert!(d.join(f).exists(), "{f} kept");
        }
        assert!(run_markers(&d).is_empty());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn patterns_are_exact() {
        assert!(is_pattern_output(".summary.json.tmp.17"));
        assert!(!is_pattern_output(".summary.json.tmp."));
        assert!(!is_pattern_output(".mine.json.tmp.17"));
        assert!(is_frame("frame_000000100.vtu"));
        assert!(!is_frame("frame_100.vtu"));
    }
}
