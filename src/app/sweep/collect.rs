//! Collecting a sweep: the lift evaluation of every finished case against its reference
//! run (`lift_<case>.json`), then `sweep.csv`, `sweep_seeds.csv` and the figures. A case
//! not finished, or whose summary cannot be read, is reported as missing, not rerun.

use super::plan::{Plan, finished};
use super::table::write_table;
use crate::lift::experiment::{LiftResult, evaluate};
use crate::output::atomic::write_atomic;

/// Evaluate the finished cases of a sweep: `lift_<case>.json`, `sweep.csv` and the figures.
/// Returns the results and the cases without a result (not finished, or their evaluation
/// failed, which is added to `failures`).
pub fn collect(
    plan: &Plan,
    threads: usize,
    failures: &mut Vec<String>,
) -> Result<(Vec<LiftResult>, Vec<String>), String> {
    let sw = &plan.sweep;
    let sigma = sw.vdv_sigma.unwrap_or(std::f64::consts::PI / 6.0);
    let mut results = vec![];
    let mut missing = vec![];
    for (c, t) in plan.cases.iter().zip(&plan.runs) {
        let refdir = &plan.refs[t.group].dir;
        // the case and its reference run, each finished and of its own scene
        let checks = [
            (&t.dir, &t.scene, String::new()),
            (
                refdir,
                &plan.refs[t.group].scene,
                format!("its reference {}: ", refdir.display()),
            ),
        ];
        let blocked = checks
            .iter()
            .find_map(|(dir, scene, what)| match finished(dir, scene) {
                Ok(true) => None,
                Ok(false) => Some((format!("{what}not finished"), None)),
                Err(e) => Some((
                    format!("{what}unreadable summary, or another scene's run"),
                    Some(e),
                )),
            });
        if let Some((why, err)) = blocked {
            missing.push(format!("{} {} ({why})", t.id(), t.dir.display()));
            if let Some(e) = err {
                failures.push(format!("collecting {}: {e}", c.tag()));
            }
            continue;
        }
        match evaluate(&t.dir, Some(refdir), sigma) {
            Ok(r) => {
                let _ = write_atomic(
                    &plan.out.join(format!("lift_{}.json", c.tag())),
                    serde_json::to_string_pretty(&r)
                        .unwrap_or_default()
                        .as_bytes(),
                );
                results.push(r);
            }
            Err(e) => {
                missing.push(format!(
                    "{} {} (evaluation failed)",
                    t.id(),
                    t.dir.display()
                ));
                failures.push(format!("evaluating {}: {e}", c.tag()));
            }
        }
    }
    write_table(&plan.out, sw, &results, threads).map_err(|e| e.to_string())?;
    if let Err(e) = crate::app::plot::plot_sweep(&plan.out, &results) {
        failures.push(format!("plotting: {e}"));
    }
    Ok((results, missing))
}
