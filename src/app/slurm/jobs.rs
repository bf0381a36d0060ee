//! Which SLURM jobs a submission makes, from the sweep's plan, the done markers and the
//! queue. Only tasks with no done marker that are neither pending nor running are submitted:
//! - one job per developed flow (the runs the sweep's cache shares: angle and seed);
//! - one job per reference run, `afterok` on its flow;
//! - the intruder cases as job arrays, one per (flow, reference) group (a dependency applies
//!   to a whole array), `afterok` on the flow, `K` cases per array task (`--cases-per-task`),
//!   split into arrays of at most MaxArraySize tasks;
//! - a collect job `afterany` on every job of the sweep still in the queue or submitted now.
//!
//! A dependency on a flow names the flow's job when it is queued or submitted now, and nothing
//! when its done marker exists (a finished job may be gone from the controller's memory, and
//! `afterok` on an unknown job id is an invalid dependency).

use super::queue::InQueue;
use crate::app::sweep::{Plan, Task};
use crate::scene::derived::{ASSUMED_THROUGHPUT, derive};
use std::collections::BTreeMap;

/// A job a dependency names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Dep {
    /// A job already in the queue (its id, `123` or `123_4`).
    Queued(String),
    /// A job of this submission (its index in the list).
    New(usize),
}

/// What a job runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JobKind {
    Flow,
    Reference,
    Cases,
    Collect,
}

/// One job to submit.
#[derive(Debug, Clone, PartialEq)]
pub struct JobSpec {
    /// Its name within the sweep (`flow-0`, `ref-1`, `cases-0`, `cases-0-part1`, `collect`).
    pub name: String,
    pub kind: JobKind,
    /// One line on what it computes, for the script's header.
    pub about: String,
    /// The sweep tasks of each array task (one entry for a plain job).
    pub tasks: Vec<Vec<String>>,
    pub array: bool,
    pub after_ok: Vec<Dep>,
    pub after_any: Vec<Dep>,
    /// Estimated wall time of its longest (array) task on `threads` threads [s].
    pub estimate_s: f64,
    /// Estimated peak memory of one of its tasks [B].
    pub memory_bytes: f64,
}

/// Estimated wall time [s] and memory [B] of one task on `threads` threads: `granlift
/// check`'s throughput, for the steps the task runs from its developed flow.
pub fn estimate(t: &Task, develop: f64, threads: usize) -> (f64, f64) {
    let d = derive(&t.scene);
    let from = if t.from.is_some() { develop } else { 0.0 };
    let frac = ((t.scene.time.duration - from) / t.scene.time.duration).clamp(0.0, 1.0);
    let rate = if threads >= 2 {
        ASSUMED_THROUGHPUT[1] * threads as f64 / 2.0
    } else {
        ASSUMED_THROUGHPUT[0]
    };
    let ps = d.mobile.max(1) as f64 * d.steps as f64 * frac;
    (ps / rate, d.memory_bytes)
}

/// The jobs to submit.
pub fn plan_jobs(
    plan: &Plan,
    done: &dyn Fn(&Task) -> bool,
    queued: &BTreeMap<String, InQueue>,
    cases_per_task: usize,
    max_array_size: usize,
    threads: usize,
) -> Vec<JobSpec> {
    let develop = plan.sweep.develop;
    let mut jobs: Vec<JobSpec> = vec![];
    let open = |t: &Task| !done(t) && !queued.contains_key(&t.id());
    let single = |name: String, kind, about: String, t: &Task, after_ok: Vec<Dep>| {
        let (e, m) = estimate(t, develop, threads);
        JobSpec {
            name,
            kind,
            about,
            tasks: vec![vec![t.id()]],
            array: false,
            after_ok,
            after_any: vec![],
            estimate_s: e,
            memory_bytes: m,
        }
    };
    let mut flow_dep: Vec<Option<Dep>> = vec![];
    for t in &plan.flows {
        flow_dep.push(if open(t) {
            jobs.push(single(
                format!("flow-{}", t.index),
                JobKind::Flow,
                t.label.clone(),
                t,
                vec![],
            ));
            Some(Dep::New(jobs.len() - 1))
        } else {
            queued
                .get(&t.id())
                .map(|q| Dep::Queued(q.dependency.clone()))
        });
    }
    for t in plan.refs.iter().filter(|t| open(t)) {
        jobs.push(single(
            format!("ref-{}", t.index),
            JobKind::Reference,
            t.label.clone(),
            t,
            flow_dep[t.flow].iter().cloned().collect(),
        ));
    }
    for g in &plan.refs {
        let cases: Vec<&Task> = plan
            .runs
            .iter()
            .filter(|t| t.group == g.index && open(t))
            .collect();
        let per: Vec<&[&Task]> = cases.chunks(cases_per_task.max(1)).collect();
        let parts: Vec<&[&[&Task]]> = per.chunks(max_array_size.max(1)).collect();
        for (p, part) in parts.iter().enumerate() {
            let name = if parts.len() > 1 {
                format!("cases-{}-part{p}", g.index)
            } else {
                format!("cases-{}", g.index)
            };
            let (mut est, mut mem) = (0.0f64, 0.0f64);
            for chunk in part.iter() {
                let mut e = 0.0;
                for t in chunk.iter() {
                    let (a, b) = estimate(t, develop, threads);
                    e += a;
                    mem = mem.max(b);
                }
                est = est.max(e);
            }
            jobs.push(JobSpec {
                name,
                kind: JobKind::Cases,
                about: format!(
                    "intruder cases of the {} ({} per array task)",
                    g.label,
                    cases_per_task.max(1)
                ),
                tasks: part
                    .iter()
                    .map(|c| c.iter().map(|t| t.id()).collect())
                    .collect(),
                array: true,
                after_ok: flow_dep[g.flow].iter().cloned().collect(),
                after_any: vec![],
                estimate_s: est,
                memory_bytes: mem,
            });
        }
    }
    if !jobs.is_empty() {
        let mut after: Vec<Dep> = (0..jobs.len()).map(Dep::New).collect();
        let mut seen: Vec<String> = queued
            .values()
            .map(|q| q.dependency.split('_').next().unwrap_or("").to_string())
            .collect();
        seen.sort();
        seen.dedup();
        after.extend(seen.into_iter().map(Dep::Queued));
        jobs.push(JobSpec {
            name: "collect".into(),
            kind: JobKind::Collect,
            about: "sweep.csv, the figures and missing.txt from what finished".into(),
            tasks: vec![vec![]],
            array: false,
            after_ok: vec![],
            after_any: after,
            estimate_s: 60.0,
            memory_bytes: 0.0,
        });
    }
    jobs
}

#[cfg(test)]
mod tests {
    use super::super::queue::Queued;
    use super::*;
    use crate::app::sweep::Kind;
    use std::path::Path;

    fn plan() -> Plan {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        Plan::load(
            &root.join("scenes/tests/sweep_slurm.ron"),
            &std::env::temp_dir().join("granlift-jobs-test/out"),
            None,
            &[],
            false,
        )
        .unwrap()
    }

    #[test]
    fn a_fresh_sweep_is_flow_reference_case_arrays_and_collect() {
        let p = plan();
        let jobs = plan_jobs(&p, &|_| false, &BTreeMap::new(), 2, 1, 1);
        let names: Vec<&str> = jobs.iter().map(|j| j.name.as_str()).collect();
        // 3 cases, 2 per array task, arrays of at most 1 task: two parts
        assert_eq!(
            names,
            [
                "flow-0",
                "ref-0",
                "cases-0-part0",
                "cases-0-part1",
                "collect"
            ]
        );
        assert_eq!(jobs[2].tasks, [vec!["case:0".to_string(), "case:1".into()]]);
        assert_eq!(jobs[3].tasks, [vec!["case:2".to_string()]]);
        assert_eq!(jobs[1].after_ok, [Dep::New(0)]);
        assert_eq!(jobs[2].after_ok, [Dep::New(0)]);
        assert_eq!(
            jobs[4].after_any,
            [Dep::New(0), Dep::New(1), Dep::New(2), Dep::New(3)]
        );
        assert!(
            jobs[2].estimate_s > jobs[1].estimate_s,
            "two cases per task"
        );
    }

    #[test]
    fn done_and_queued_tasks_are_not_submitted_again() {
        let p = plan();
        let mut queued = BTreeMap::new();
        queued.insert(
            "case:1".to_string(),
            InQueue {
                state: Queued::Running,
                slurm_state: "RUNNING".into(),
                job: "9_1".into(),
                own_id: "11".into(),
                dependency: "9_1".into(),
            },
        );
        let jobs = plan_jobs(&p, &|t| t.kind == Kind::Flow, &queued, 1, 1001, 1);
        let names: Vec<&str> = jobs.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["ref-0", "cases-0", "collect"]);
        assert!(
            jobs[0].after_ok.is_empty(),
            "the flow is done: no dependency"
        );
        assert_eq!(
            jobs[1].tasks,
            [vec!["case:0".to_string()], vec!["case:2".to_string()]]
        );
        // the collect waits for the queued array as a whole
        assert_eq!(
            jobs[2].after_any,
            [Dep::New(0), Dep::New(1), Dep::Queued("9".into())]
        );
        // everything done: nothing at all, not even a collect
        assert!(plan_jobs(&p, &|_| true, &BTreeMap::new(), 1, 1001, 1).is_empty());
    }
}
