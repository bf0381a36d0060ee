//! The plan of a sweep: every run it makes (developed flows, cached by the hash of their
//! scene; reference runs; intruder cases), as tasks with their scene, folder and the folder
//! they start from, in the order the local sweep runs them; and whether a task's folder
//! holds its finished run (its `summary.json` records all steps, or the adaptive stop ended
//! it).

use super::cases::{Case, case_scene, cases, dev_scene, ref_scene};
use super::file::{Sweep, check_until_se, load_inputs};
use crate::scene::schema::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Particle-steps per second and core that `--plan` converts to core-hours: the developed
/// chute25 flow on one core of this project's 2-core VMs (README, Performance).
pub const PLAN_RATE: f64 = 1.2e7;

fn hash_of(scene: &Scene) -> String {
    crate::sim::checkpoint::scene_hash(scene)[..16].to_string()
}

/// Whether a run folder holds a finished run of `scene` (its `summary.json` records all
/// steps, or the adaptive stop ended it). No summary: not finished; a malformed one is an
/// error (file, line, column), not a reason to run the case again.
///
/// A finished run of *another* scene is an error too: the folder's done marker records the
/// scene's hash, which must be this scene's. Taking it as finished would pair this sweep's parameters with another run's
/// numbers (a reference run made before the sweep gained a size lacks that size's probe
/// channel); running over it would destroy finished work. The hash blanks the duration
/// ([`crate::sim::checkpoint::scene_hash`]), so a run extended in time is the same scene.
pub fn finished(dir: &Path, scene: &Scene) -> Result<bool, String> {
    same_scene(dir, scene)?;
    let path = dir.join("summary.json");
    let Some(v) = crate::output::reader::read_json_if_present::<serde_json::Value>(&path)? else {
        return Ok(false);
    };
    let done = v["steps"].as_u64().ok_or_else(|| {
        format!(
            "{}: no field `steps` with a whole number of steps",
            path.display()
        )
    })?;
    let steps = (scene.time.duration / scene.time.dt).round() as u64;
    // a run its adaptive stop ended before the cap is complete too
    let stopped = scene.time.until_se.is_some()
        && v[crate::app::run::UNTIL_SE_STOP]["step"].as_u64() == Some(done);
    Ok(done == steps || stopped)
}

/// An error when the folder's done marker records another scene than `scene` (checked
/// before the steps: a different duration or stop must not turn another scene's finished
/// run into an unfinished run of this one, which the task would then run over).
pub fn same_scene(dir: &Path, scene: &Scene) -> Result<(), String> {
    let want = crate::sim::checkpoint::scene_hash(scene);
    match recorded_hash(dir) {
        Some((found, from)) if found != want => Err(format!(
            "{} holds a finished run of a different scene (the scene hash in its {from} is \
             {}…, this task's is {}…): the sweep file, an override or the granlift version \
             changed what this run computes. It is not reused and not overwritten: give the \
             sweep another --out, or move that folder away to run it afresh",
            dir.display(),
            &found[..found.len().min(16)],
            &want[..16]
        )),
        _ => Ok(()),
    }
}

/// The scene hash a run folder's done marker records (`sweep_task` writes it from the very
/// scene the task ran); `None` without a marker (a folder from before the markers, or a run
/// made by hand, such as a developed flow continued with `granlift run --from`: its
/// `scene.ron` is the resolved scene of that run, not the task's, so it cannot decide).
fn recorded_hash(dir: &Path) -> Option<(String, &'static str)> {
    let text = std::fs::read_to_string(dir.join("done.json")).ok()?;
    let v = serde_json::from_str::<serde_json::Value>(&text).ok()?;
    Some((v["scene_hash"].as_str()?.to_string(), "done.json"))
}

/// What a task of a sweep computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Kind {
    /// The developed flow of a (θ, seed), cached by its scene's hash.
    Flow,
    /// The reference run of a (θ, seed, y0).
    Reference,
    /// One intruder case.
    Case,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Flow => "flow",
            Kind::Reference => "ref",
            Kind::Case => "case",
        }
    }

    pub fn parse(s: &str) -> Option<Kind> {
        match s {
            "flow" => Some(Kind::Flow),
            "ref" => Some(Kind::Reference),
            "case" => Some(Kind::Case),
            _ => None,
        }
    }
}

/// One run of a sweep: its scene, its folder and the folder it starts from.
#[derive(Debug, Clone)]
pub struct Task {
    pub kind: Kind,
    /// Position among the tasks of its kind.
    pub index: usize,
    pub label: String,
    pub scene: Scene,
    pub dir: PathBuf,
    /// The developed flow it starts from (`None` for a flow).
    pub from: Option<PathBuf>,
    /// Index of its flow among the flows.
    pub flow: usize,
    /// For a case: index of the reference run of its (θ, seed, y0); for a reference, its own.
    pub group: usize,
}

impl Task {
    /// `kind:index`, the name a task has on the command line and in the SLURM ledger.
    pub fn id(&self) -> String {
        format!("{}:{}", self.kind.name(), self.index)
    }
}

/// Every run of a sweep, in the order the local sweep runs them.
#[derive(Debug, Clone)]
pub struct Plan {
    pub sweep: Sweep,
    pub base: Scene,
    pub out: PathBuf,
    pub cache: PathBuf,
    pub cases: Vec<Case>,
    pub flows: Vec<Task>,
    pub refs: Vec<Task>,
    /// The intruder cases, in the order of [`Plan::cases`].
    pub runs: Vec<Task>,
}

impl Plan {
    /// The plan of the sweep file `path` into `out` (developed flows in `cache`, default
    /// `<out>/../cache`).
    /// `sets` and `allow_large`: the `--set` overrides and `--allow-large` (see
    /// [`load_inputs`]); every task of the plan must be loaded with the same ones.
    pub fn load(
        path: &Path,
        out: &Path,
        cache: Option<&Path>,
        sets: &[String],
        allow_large: bool,
    ) -> Result<Plan, String> {
        let (sw, base) = load_inputs(path, sets, allow_large)
            .map_err(|e| format!("{:?}", miette::Report::new(e)))?;
        check_until_se(path, &sw)?;
        let cache = cache
            .map(Path::to_path_buf)
            .unwrap_or_else(|| out.parent().unwrap_or(Path::new(".")).join("cache"));
        let all = cases(&sw, &base);
        let mut pairs: Vec<(f64, u64)> = all.iter().map(|c| (c.theta, c.seed)).collect();
        pairs.dedup();
        pairs.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        pairs.dedup();
        let mut y0s: Vec<f64> = all.iter().map(|c| c.y0).collect();
        y0s.sort_by(f64::total_cmp);
        y0s.dedup();
        let flows: Vec<Task> = pairs
            .iter()
            .enumerate()
            .map(|(k, &(th, seed))| {
                let s = dev_scene(&sw, &base, th, seed);
                Task {
                    kind: Kind::Flow,
                    index: k,
                    label: format!("develop θ={th}° seed {seed}"),
                    dir: cache.join(format!("dev_{}", hash_of(&s))),
                    scene: s,
                    from: None,
                    flow: k,
                    group: 0,
                }
            })
            .collect();
        let flow_of = |th: f64, seed: u64| {
            pairs
                .iter()
                .position(|&p| p == (th, seed))
                .expect("every case's (θ, seed) is a flow")
        };
        let mut refs = vec![];
        for (f, &(th, seed)) in pairs.iter().enumerate() {
            for &y0 in &y0s {
                let k = refs.len();
                refs.push(Task {
                    kind: Kind::Reference,
                    index: k,
                    label: format!("reference θ={th}° seed {seed} y0={y0}"),
                    scene: ref_scene(&sw, &base, th, seed, y0),
                    dir: out.join(format!("ref_th{th}_s{seed}_y{y0}")),
                    from: Some(flows[f].dir.clone()),
                    flow: f,
                    group: k,
                });
            }
        }
        let runs = all
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let f = flow_of(c.theta, c.seed);
                let y = y0s.iter().position(|&y| y == c.y0).unwrap_or(0);
                Task {
                    kind: Kind::Case,
                    index: k,
                    label: format!("case {}", c.tag()),
                    scene: case_scene(&sw, &base, c),
                    dir: out.join(format!("case_{}", c.tag())),
                    from: Some(flows[f].dir.clone()),
                    flow: f,
                    group: f * y0s.len() + y,
                }
            })
            .collect();
        Ok(Plan {
            sweep: sw,
            base,
            out: out.to_path_buf(),
            cache,
            cases: all,
            flows,
            refs,
            runs,
        })
    }

    /// Particle-steps of the flows, the references and the cases (mobile particles × the
    /// steps each runs: a flow from t = 0, the others from the developed state).
    pub fn particle_steps(&self) -> [f64; 3] {
        let of = |ts: &[Task]| -> f64 {
            ts.iter()
                .map(|t| crate::app::sweep_plan::task_particle_steps(self, t))
                .sum()
        };
        [of(&self.flows), of(&self.refs), of(&self.runs)]
    }

    /// The tasks of one kind.
    pub fn tasks(&self, kind: Kind) -> &[Task] {
        match kind {
            Kind::Flow => &self.flows,
            Kind::Reference => &self.refs,
            Kind::Case => &self.runs,
        }
    }

    /// Every task: flows, references, cases.
    pub fn all(&self) -> impl Iterator<Item = &Task> {
        self.flows.iter().chain(&self.refs).chain(&self.runs)
    }

    /// The task named `kind:index`.
    pub fn task(&self, kind: Kind, index: usize) -> Result<&Task, String> {
        self.tasks(kind).get(index).ok_or_else(|| {
            format!(
                "this sweep has no {}:{index} (it has {} {} tasks, 0 to {})",
                kind.name(),
                self.tasks(kind).len(),
                kind.name(),
                self.tasks(kind).len().saturating_sub(1)
            )
        })
    }

    /// A digest of every task's folder and scene: two plans with the same identity run the
    /// same computations into the same folders.
    pub fn identity(&self) -> String {
        use sha2::{Digest, Sha256};
        let mut h = Sha256::new();
        for t in self.all() {
            h.update(t.id().as_bytes());
            h.update(t.dir.to_string_lossy().as_bytes());
            h.update(crate::sim::checkpoint::scene_hash(&t.scene).as_bytes());
            h.update(t.scene.time.duration.to_le_bytes());
        }
        h.finalize()
            .iter()
            .take(8)
            .map(|b| format!("{b:02x}"))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load;

    /// The sweep's collection reads a case's summary.json strictly: no file is an unfinished
    /// case, a malformed one is an error with file, line and column (not a case to rerun).
    #[test]
    fn a_malformed_summary_is_an_error_not_an_unfinished_case() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let s = match load::load(&root.join("scenes/quick.ron")) {
            Ok((s, _, _)) => s,
            Err(e) => panic!("{}", e.message),
        };
        let d = std::env::temp_dir().join(format!("granlift-finished-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        assert_eq!(finished(&d, &s), Ok(false));
        let steps = (s.time.duration / s.time.dt).round() as u64;
        let p = d.join("summary.json");
        std::fs::write(&p, format!("{{\"steps\": {steps}}}")).unwrap();
        assert_eq!(finished(&d, &s), Ok(true));
        std::fs::write(&p, "{\"steps\": 5}").unwrap();
        assert_eq!(finished(&d, &s), Ok(false));
        std::fs::write(&p, "{\n\"steps\": }").unwrap();
        let e = finished(&d, &s).unwrap_err();
        assert!(e.contains("summary.json:2:"), "{e}");
        std::fs::write(&p, "{\"step\": 5}").unwrap();
        let e = finished(&d, &s).unwrap_err();
        assert!(e.contains("no field `steps`"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }

    /// A finished run is this scene's only if the scene hash its done marker records is this
    /// scene's: another scene's run is an error naming the folder and the marker; without a
    /// marker the steps decide.
    #[test]
    fn a_finished_run_of_another_scene_is_an_error() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let s = match load::load(&root.join("scenes/quick.ron")) {
            Ok((s, _, _)) => s,
            Err(e) => panic!("{}", e.message),
        };
        let mut other = s.clone();
        other.seed += 1;
        let d = std::env::temp_dir().join(format!("granlift-other-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let steps = (s.time.duration / s.time.dt).round() as u64;
        std::fs::write(d.join("summary.json"), format!("{{\"steps\": {steps}}}")).unwrap();
        let hash = crate::sim::checkpoint::scene_hash;
        // no marker: the steps decide (a folder from before the markers; a scene.ron there is
        // not read)
        std::fs::write(d.join("scene.ron"), crate::scene::to_ron(&other)).unwrap();
        assert_eq!(finished(&d, &s), Ok(true));
        let marker = |h: &str| format!("{{\"scene_hash\": \"{h}\", \"steps\": {steps}}}");
        std::fs::write(d.join("done.json"), marker(&hash(&s))).unwrap();
        assert_eq!(finished(&d, &s), Ok(true));
        // the hash blanks the duration: an extended run is the same scene
        let mut longer = s.clone();
        longer.time.duration *= 2.0;
        assert_eq!(hash(&longer), hash(&s));
        std::fs::write(d.join("done.json"), marker(&hash(&other))).unwrap();
        let e = finished(&d, &s).unwrap_err();
        assert!(
            e.contains("different scene")
                && e.contains("done.json")
                && e.contains(&d.display().to_string()),
            "{e}"
        );
        // checked before the steps: another scene's run of a different length is an error
        // too, not an unfinished run of this scene to be run over
        std::fs::write(d.join("summary.json"), "{\"steps\": 5}").unwrap();
        assert!(finished(&d, &s).unwrap_err().contains("different scene"));
        std::fs::write(d.join("done.json"), marker(&hash(&s))).unwrap();
        assert_eq!(finished(&d, &s), Ok(false));
        let _ = std::fs::remove_dir_all(&d);
    }
}
