//! `granlift sweep SWEEP --out DIR --status`: where each task of a sweep stands, from the done
//! markers on disk and, when SLURM is there, `squeue -r` mapped through the ledger. Works
//! without SLURM (and for a local sweep): then the markers and run folders alone decide.

use super::ledger::Ledger;
use super::queue::{InQueue, Queued};
use crate::app::sweep::{Plan, Task};
use crate::app::sweep_task::is_done;
use std::collections::BTreeMap;

/// The state of one task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum State {
    Done,
    Running,
    Pending,
    /// Submitted (or started) and neither done nor in the queue.
    Failed,
    NeverRun,
}

impl State {
    pub fn word(self) -> &'static str {
        match self {
            State::Done => "done",
            State::Running => "running",
            State::Pending => "pending",
            State::Failed => "failed",
            State::NeverRun => "never run",
        }
    }
}

/// One line of the status.
#[derive(Debug, Clone)]
pub struct Line {
    pub task: String,
    pub label: String,
    pub state: State,
    pub note: String,
}

/// The status of every task of `plan`.
pub fn status(
    plan: &Plan,
    ledger: Option<&Ledger>,
    queued: &BTreeMap<String, InQueue>,
) -> Vec<Line> {
    let submitted: std::collections::BTreeSet<&String> = ledger
        .map(|l| {
            l.jobs
                .iter()
                .flat_map(|e| e.tasks.iter().flatten())
                .collect()
        })
        .unwrap_or_default();
    plan.all()
        .map(|t: &Task| {
            let id = t.id();
            let (state, note) = if let Err(e) = crate::app::sweep::same_scene(&t.dir, &t.scene) {
                (State::Failed, e)
            } else if is_done(t) {
                (State::Done, String::new())
            } else if let Some(q) = queued.get(&id) {
                let s = match q.state {
                    Queued::Running => State::Running,
                    Queued::Pending => State::Pending,
                };
                (s, format!("job {} {}", q.job, q.slurm_state))
            } else if t.dir.join("checkpoint.bin").exists() && t.dir.join("thermo.csv").exists() {
                (
                    State::Failed,
                    "stopped with a checkpoint; a resubmission resumes it".into(),
                )
            } else if submitted.contains(&id) {
                (
                    State::Failed,
                    "submitted, not in the queue, no done marker".into(),
                )
            } else {
                (State::NeverRun, String::new())
            };
            Line {
                task: id,
                label: t.label.clone(),
                state,
                note,
            }
        })
        .collect()
}

/// The status as text: one line per task, then the totals.
pub fn report(lines: &[Line], queue_note: Option<&str>) -> String {
    let mut s = String::new();
    for l in lines {
        s += &format!("{:<9} {:<10} {}", l.task, l.state.word(), l.label);
        if !l.note.is_empty() {
            s += &format!("  ({})", l.note);
        }
        s += "\n";
    }
    let count = |st: State| lines.iter().filter(|l| l.state == st).count();
    s += &format!(
        "total {}: {} done, {} running, {} pending, {} failed, {} never run\n",
        lines.len(),
        count(State::Done),
        count(State::Running),
        count(State::Pending),
        count(State::Failed),
        count(State::NeverRun)
    );
    if let Some(n) = queue_note {
        s += &format!("({n}: running and pending are not known; from the done markers only)\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_totals_count_every_state() {
        let l = |task: &str, state| Line {
            task: task.into(),
            label: "x".into(),
            state,
            note: String::new(),
        };
        let r = report(
            &[
                l("flow:0", State::Done),
                l("case:0", State::Running),
                l("case:1", State::Failed),
                l("case:2", State::NeverRun),
            ],
            Some("squeue is not on PATH"),
        );
        assert!(
            r.contains("total 4: 1 done, 1 running, 0 pending, 1 failed, 1 never run"),
            "{r}"
        );
        assert!(r.contains("from the done markers only"), "{r}");
    }
}
