//! The queue as SLURM shows it: `squeue -h -r -o '%F|%K|%T|%A'`, one line per job and per
//! array task (`-r`), mapped through the ledger to the sweep's tasks. Only the queue is
//! asked, never `sacct` (which needs an accounting database that many clusters lack).

use super::ledger::Ledger;
use std::collections::BTreeMap;
use std::process::Command;

/// Where a queued task stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Queued {
    Pending,
    Running,
}

/// A task's job in the queue.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InQueue {
    pub state: Queued,
    /// SLURM's state word (`PENDING`, `RUNNING`, ...).
    pub slurm_state: String,
    /// The id to name it by: `123` or, for an array task, `123_4`.
    pub job: String,
    /// The job id of the task itself (an array task has its own).
    pub own_id: String,
    /// The id a dependency on it names (`123` or `123_4`).
    pub dependency: String,
}

/// One line of `squeue -r`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Row {
    /// `%F`: the array job id (the job id for a plain job).
    pub array_id: String,
    /// `%K`: the array task id, `None` for a plain job.
    pub task: Option<String>,
    /// `%T`: the state.
    pub state: String,
    /// `%A`: the job's own id.
    pub own_id: String,
}

/// Parse `squeue -h -r -o '%F|%K|%T|%A'`.
pub fn parse(text: &str) -> Vec<Row> {
    text.lines()
        .filter_map(|l| {
            let v: Vec<&str> = l.trim().split('|').collect();
            if v.len() != 4 {
                return None;
            }
            Some(Row {
                array_id: v[0].to_string(),
                task: (v[1] != "N/A" && !v[1].is_empty()).then(|| v[1].to_string()),
                state: v[2].to_string(),
                own_id: v[3].to_string(),
            })
        })
        .collect()
}

/// The queue, or why it cannot be read.
pub fn read() -> Result<Vec<Row>, String> {
    if super::which("squeue").is_none() {
        return Err("squeue is not on PATH".into());
    }
    let o = Command::new("squeue")
        .args(["-h", "-r", "-o", "%F|%K|%T|%A"])
        .output()
        .map_err(|e| format!("cannot run squeue: {e}"))?;
    if !o.status.success() {
        return Err(format!(
            "squeue failed: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        ));
    }
    Ok(parse(&String::from_utf8_lossy(&o.stdout)))
}

/// Whether a queue state counts as running (else pending; ended states are not queued).
fn classify(state: &str) -> Option<Queued> {
    match state {
        "RUNNING" | "COMPLETING" | "CONFIGURING" | "STAGE_OUT" | "SIGNALING" => {
            Some(Queued::Running)
        }
        "PENDING" | "REQUEUED" | "REQUEUE_HOLD" | "REQUEUE_FED" | "RESV_DEL_HOLD" | "SUSPENDED"
        | "RESIZING" | "STOPPED" => Some(Queued::Pending),
        _ => None,
    }
}

/// The sweep tasks (`case:3`) with a job in the queue.
pub fn tasks_in_queue(ledger: &Ledger, rows: &[Row]) -> BTreeMap<String, InQueue> {
    let mut m = BTreeMap::new();
    for r in rows {
        let Some(e) = ledger.entry(&r.array_id) else {
            continue;
        };
        let Some(state) = classify(&r.state) else {
            continue;
        };
        let (tasks, job) = match (&r.task, e.array) {
            (Some(k), true) => {
                let Some(ts) = k.parse::<usize>().ok().and_then(|i| e.tasks.get(i)) else {
                    continue;
                };
                (ts, format!("{}_{k}", r.array_id))
            }
            (_, _) => match e.tasks.first() {
                Some(ts) => (ts, r.array_id.clone()),
                None => continue,
            },
        };
        for t in tasks {
            m.insert(
                t.clone(),
                InQueue {
                    state,
                    slurm_state: r.state.clone(),
                    job: job.clone(),
                    own_id: r.own_id.clone(),
                    dependency: job.clone(),
                },
            );
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::super::ledger::Entry;
    use super::*;

    #[test]
    fn array_tasks_map_to_their_cases_one_by_one() {
        let rows =
            parse("7|N/A|RUNNING|7\n9|0|RUNNING|10\n9|1|PENDING|9\n11|N/A|PENDING|11\nbad line\n");
        assert_eq!(rows.len(), 4);
        let l = Ledger {
            jobs: vec![
                Entry {
                    job_id: "7".into(),
                    name: "flow-0".into(),
                    round: 1,
                    script: "f.sh".into(),
                    array: false,
                    tasks: vec![vec!["flow:0".into()]],
                },
                Entry {
                    job_id: "9".into(),
                    name: "cases-0".into(),
                    round: 1,
                    script: "c.sh".into(),
                    array: true,
                    tasks: vec![
                        vec!["case:0".into(), "case:1".into()],
                        vec!["case:2".into()],
                    ],
                },
            ],
            ..Ledger::default()
        };
        let q = tasks_in_queue(&l, &rows);
        assert_eq!(q.len(), 4, "{q:?}");
        assert_eq!(q["flow:0"].state, Queued::Running);
        assert_eq!(q["case:1"].job, "9_0");
        assert_eq!(q["case:1"].own_id, "10");
        assert_eq!(q["case:2"].state, Queued::Pending);
        assert!(!q.contains_key("cases:11"), "a job of another sweep");
    }
}
