//! Carrying out one command of the CLI ([`crate::app::cli::Command`]): load its inputs, call
//! the library function that does the work, print its report. Every failure comes back as a
//! [`Failure`]: the text to print on stderr and the exit status (2 for bad input such as an
//! invalid scene file, 1 for a failed run, 130 for a run interrupted with a checkpoint), so
//! `main.rs` only prints it and exits.

use crate::app::cli::Command;
pub use crate::app::failure::Failure;
use crate::app::{bench, check, export, import_lammps, plot, run, speed_error, sweep, tile};
use crate::lift::experiment;
use crate::output::{atomic, checkpoint};
use crate::scene::{self, Scene};
use std::path::{Path, PathBuf};

/// Carry out `command`.
pub fn execute(command: Command) -> Result<(), Failure> {
    match command {
        Command::Check { scene, args } => {
            let (s, warnings) = load(&scene, &args.load_options())?;
            print!("{}", check::report(&s, &warnings));
            Ok(())
        }
        Command::Lift {
            run,
            reference,
            vdv_sigma,
            json,
        } => lift(&run, reference.as_deref(), vdv_sigma, json),
        Command::Sweep {
            sweep,
            out,
            jobs,
            threads,
            cache,
            quiet,
            plan,
            slurm,
            args,
        } => {
            if crate::app::slurm::command::execute(
                &sweep,
                out.clone(),
                threads,
                cache.clone(),
                quiet,
                &slurm,
                &args,
                || default_out(&sweep, "sweep"),
            )? {
                return Ok(());
            }
            let out = out.unwrap_or_else(|| default_out(&sweep, "sweep"));
            let threads = threads.unwrap_or((cores() / jobs.max(1)).max(1));
            let opts = sweep::SweepOptions {
                plan,
                out: out.clone(),
                jobs,
                threads,
                cache,
                quiet,
                sets: args.set.clone(),
                allow_large: args.allow_large,
            };
            // a bad sweep file, base scene or --set is bad input (exit 2), found before any run
            sweep::load_inputs(&sweep, &opts.sets, opts.allow_large).map_err(report_input)?;
            let rs = sweep::run_sweep(&sweep, &opts).map_err(Failure::error)?;
            if !quiet {
                eprintln!("sweep: {} cases in {}", rs.len(), out.display());
                print!(
                    "{}",
                    std::fs::read_to_string(out.join("sweep.csv")).unwrap_or_default()
                );
            }
            Ok(())
        }
        Command::Report {
            what,
            scene,
            out,
            average,
            lift_average,
            lift_sizes,
            quiet,
        } => {
            if what != "speed-error" {
                return Err(Failure::input(format!(
                    "unknown report `{what}`; available: speed-error"
                )));
            }
            let plan = speed_error::Plan {
                average,
                lift_average: lift_average.unwrap_or(average),
                lift_sizes,
            };
            plan.check().map_err(Failure::input)?;
            // one thread, as the report says: its speed column is per core
            thread_pool(1)?
                .install(|| speed_error::report(&scene, &out, &plan, quiet))
                .map_err(Failure::error)?;
            println!("{}", out.join("speed-vs-error.md").display());
            Ok(())
        }
        Command::ExportLammps {
            scene,
            from,
            out,
            initial,
        } => {
            let (s, _) = load(&scene, &scene::LoadOptions::default())?;
            let (text, out) = match (initial, out) {
                (false, Some(out)) => (
                    export::lammps_data(&s, &checkpoint::path_of(&from)).map_err(Failure::error)?,
                    out,
                ),
                (true, None) => (
                    export::lammps_data_initial(&s).map_err(Failure::error)?,
                    from,
                ),
                (false, None) => {
                    return Err(Failure::input(
                        "export-lammps SCENE RUN OUT: give the data file to write (or --initial OUT)",
                    ));
                }
                (true, Some(_)) => {
                    return Err(Failure::input(
                        "export-lammps SCENE --initial OUT takes no run folder",
                    ));
                }
            };
            atomic::write_atomic(&out, text.as_bytes())
                .map_err(|e| Failure::error(format!("writing {}: {e}", out.display())))
        }
        Command::ImportLammps {
            data,
            template,
            out,
            types,
            force,
        } => {
            let maps = types
                .iter()
                .map(|t| import_lammps::parse_type_map(t))
                .collect::<Result<Vec<_>, _>>()
                .map_err(Failure::input)?;
            let line = import_lammps::import(&data, &template, &out, &maps, force)
                .map_err(Failure::input)?;
            println!("{line}");
            Ok(())
        }
        Command::Plot { dir } => {
            for f in plot_folder(&dir).map_err(Failure::error)? {
                println!("{}", dir.join(f).display());
            }
            Ok(())
        }
        Command::Steady { run, from, window } => {
            let t = crate::app::steady::report(&run, from, window).map_err(Failure::error)?;
            print!("{t}");
            println!("{}", run.join("steady.csv").display());
            Ok(())
        }
        Command::Bench {
            scene,
            steps,
            threads,
            from,
            warmup,
            tile_from,
            json,
            ab_prefetch,
            kernel,
            prefetch,
            args,
        } => {
            if kernel == crate::app::cli::Kernel::Scalar {
                crate::systems::contact_pass::scan::force_scalar_kernel();
            }
            let (mut s, _) = load(&scene, &args.load_options())?;
            if let Some(src) = &tile_from {
                s = tile::tiled_scene(&s, src).map_err(Failure::input)?;
            }
            let r = thread_pool(threads)?
                .install(|| {
                    let mut sim = bench::prepare(&s, from.as_deref(), warmup)?;
                    sim.lists.prefetch = match prefetch {
                        crate::app::cli::Switch::Auto => None,
                        crate::app::cli::Switch::On => Some(true),
                        crate::app::cli::Switch::Off => Some(false),
                    };
                    drop(s);
                    // the tiled particle list has done its job; keep it out of the memory figure
                    sim.scene.particles = Vec::new();
                    sim.scene.glued = Vec::new();
                    Ok::<_, String>(bench::bench(&mut sim, steps, ab_prefetch))
                })
                .map_err(Failure::error)?;
            if json {
                println!("{}", serde_json::to_string(&r).unwrap_or_default());
            } else {
                print!("{}", bench::report(&r));
            }
            Ok(())
        }
        Command::Run {
            scene,
            out,
            duration,
            threads,
            quiet,
            resume,
            force,
            stop_after_steps,
            from,
            tile_from,
            args,
        } => {
            // a short --duration may end a run before its averaging windows start (smoke
            // tests do): only its own range is checked
            if let Some(d) = duration
                && !(d.is_finite() && d > 0.0 && d / 1.0e15 < 1.0)
            {
                return Err(Failure::input(format!(
                    "--duration must be a positive number of seconds, found {d}; allowed: (0, 1e15) s"
                )));
            }
            let (mut s, warnings) = load(&scene, &args.load_options())?;
            if !quiet {
                for w in &warnings {
                    eprintln!("{w}");
                }
            }
            if let Some(src) = &tile_from {
                s = tile::tiled_scene(&s, src).map_err(Failure::input)?;
            }
            let opts = run::RunOptions {
                out: out.unwrap_or_else(|| default_out(&scene, "run")),
                duration,
                threads: threads.unwrap_or_else(cores),
                quiet,
                resume,
                stop_after_steps,
                from,
                force,
            };
            match thread_pool(opts.threads)?.install(|| run::run(s, &scene, &opts)) {
                Ok(summary) => {
                    if !quiet {
                        eprintln!("outputs in {}", opts.out.display());
                        if let (Some(h), Some(p)) = (summary.h_c_m, summary.phi_bulk) {
                            eprintln!("h_c = {h:.4} m, bulk φ = {p:.4} (time-averaged)");
                        }
                    }
                    Ok(())
                }
                Err(run::RunError::Interrupted {
                    step,
                    t,
                    dir,
                    scene,
                    ..
                }) => Err(Failure {
                    code: 130,
                    message: Some(format!(
                        "interrupted at step {step} (t = {t:.4} s); checkpoint written.\n\
                         resume with: granlift run {scene}{} --resume --out {dir}",
                        args.set
                            .iter()
                            .map(|a| format!(" --set '{a}'"))
                            .collect::<String>()
                    )),
                }),
                // an occupied folder or an unreadable checkpoint is bad input, not a failed run
                Err(e @ (run::RunError::Occupied(_) | run::RunError::Checkpoint(_))) => {
                    Err(Failure::input(e))
                }
                Err(e) => Err(Failure::error(e)),
            }
        }
    }
}

/// Load and validate a scene with the command's `--set` overrides; a bad scene file or
/// override is reported with miette (file, line, column, the offending line, what is
/// allowed) and exits with 2.
fn load(path: &Path, opts: &scene::LoadOptions) -> Result<(Scene, Vec<String>), Failure> {
    scene::load_with(path, opts)
        .map(|(s, _, w)| (s, w))
        .map_err(report_input)
}

/// Print a scene error with miette; exit status 2.
fn report_input(e: scene::SceneError) -> Failure {
    eprintln!("{:?}", miette::Report::new(e));
    Failure {
        code: 2,
        message: None,
    }
}

/// `runs/<stem of the input file>` (or `runs/<fallback>`).
fn default_out(input: &Path, fallback: &str) -> PathBuf {
    let stem = input
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| fallback.into());
    PathBuf::from("runs").join(stem)
}

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Evaluate an intruder run, print the result and keep it as `lift.json` in the run folder.
fn lift(dir: &Path, reference: Option<&Path>, sigma: f64, json: bool) -> Result<(), Failure> {
    let r = experiment::evaluate(dir, reference, sigma).map_err(Failure::error)?;
    let text = serde_json::to_string_pretty(&r).unwrap_or_default();
    if json {
        println!("{text}");
    } else {
        print!("{}", experiment::report(&r));
    }
    // a convenience copy: the report above is the result, so a read-only folder is no error
    let _ = atomic::write_atomic(&dir.join("lift.json"), text.as_bytes());
    Ok(())
}

/// The figures of a sweep folder (it has a `sweep.csv`; the cases' `lift_*.json`) or of a
/// run folder.
fn plot_folder(dir: &Path) -> Result<Vec<String>, String> {
    if !dir.join("sweep.csv").exists() {
        return plot::plot_run(dir);
    }
    let mut rs = vec![];
    let rd = std::fs::read_dir(dir).map_err(|e| format!("cannot list {}: {e}", dir.display()))?;
    let mut files: Vec<PathBuf> = rd
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().is_some_and(|n| {
                let n = n.to_string_lossy();
                n.starts_with("lift_") && n.ends_with(".json")
            })
        })
        .collect();
    files.sort();
    for p in files {
        // a case's result that cannot be read is an error, not a point missing from a figure
        rs.push(crate::output::reader::read_json::<experiment::LiftResult>(
            &p,
        )?);
    }
    plot::plot_sweep(dir, &rs)
}

/// The pool (and so the step's thread team) for `threads` threads. The team's workers
/// busy-wait between the passes of a step, so more threads than cores slows a run down
/// (the measurement: docs/performance.md, "Thread timing"): say so, but do what was asked.
fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, Failure> {
    let cores = cores();
    if threads > cores {
        eprintln!(
            "warning: {threads} threads on {cores} cores: the step's threads wait for each other \
             busily, so a run with more threads than cores is slower; --threads {cores} is faster"
        );
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Failure::error(format!("cannot start {threads} threads: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_output_folder_defaults_to_runs_and_the_file_stem() {
        assert_eq!(
            default_out(Path::new("scenes/chute25.ron"), "run"),
            PathBuf::from("runs/chute25")
        );
        assert_eq!(
            default_out(Path::new(""), "sweep"),
            PathBuf::from("runs/sweep")
        );
    }

    #[test]
    fn an_unknown_report_is_bad_input() {
        let f = execute(Command::Report {
            what: "speed".into(),
            scene: "x.ron".into(),
            out: "docs".into(),
            average: 1.0,
            lift_average: None,
            lift_sizes: vec![8.0],
            quiet: true,
        })
        .unwrap_err();
        assert_eq!(f.code, 2);
        assert!(f.message.unwrap().contains("available: speed-error"));
    }

    #[test]
    fn a_missing_scene_file_exits_with_2() {
        let f = execute(Command::Check {
            scene: "no/such/scene.ron".into(),
            args: Default::default(),
        })
        .unwrap_err();
        assert_eq!(f.code, 2);
    }
}
