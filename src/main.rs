//! The granlift command line: parse, load the scene, run, report.

use clap::{Parser, Subcommand};
use granlift::app::{check, run};
use granlift::scene;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "granlift",
    version,
    about = "DEM simulator for dense granular flows"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene.
    Run {
        /// The scene file (RON).
        scene: PathBuf,
        /// Output folder (default: runs/<scene file stem>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the scene's duration [s].
        #[arg(long)]
        duration: Option<f64>,
        /// Worker threads (default: all cores). Results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
        /// Continue from the checkpoint in the output folder.
        #[arg(long)]
        resume: bool,
        /// Stop with a checkpoint after this many steps (testing the resume path).
        #[arg(long, hide = true)]
        stop_after_steps: Option<u64>,
        /// Start from the final state of another run (its folder or checkpoint file).
        #[arg(long)]
        from: Option<PathBuf>,
    },
    /// Validate a scene and print its derived numbers; runs nothing.
    Check { scene: PathBuf },
    /// Evaluate an intruder run: lift ± error, ΔP/P0, ΔT/T0 and the models.
    Lift {
        run: PathBuf,
        /// The intruder-free reference run (same flow) for ΔP, ΔT, φ, I_θ.
        #[arg(long)]
        reference: Option<PathBuf>,
        /// Scale Σ of van der Vaart's Saffman term (S = Σ ρ_p g_y d_p²).
        #[arg(long, default_value_t = std::f64::consts::PI / 6.0)]
        vdv_sigma: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Run a sweep of intruder cases (resumable), write sweep.csv and the figures.
    Sweep {
        sweep: PathBuf,
        /// Output folder (default: runs/<sweep file stem>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Cases run at the same time.
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Threads per case (default: all cores / jobs).
        #[arg(long)]
        threads: Option<usize>,
        /// Folder of developed states shared between sweeps (default: <out>/../cache).
        #[arg(long)]
        cache: Option<PathBuf>,
        #[arg(long)]
        quiet: bool,
        /// Print the run folders and stop.
        #[arg(long)]
        plan: bool,
    },
    /// Write a run's state (checkpoint) as a LAMMPS data file (atom_style sphere, SI units).
    ExportLammps {
        scene: PathBuf,
        /// A run folder or checkpoint file.
        from: PathBuf,
        /// The data file to write.
        out: PathBuf,
    },
    /// Reports: `speed-error` runs the chute at several time steps, integrators and skins and
    /// writes docs/speed-vs-error.md and .svg.
    Report {
        /// Which report (speed-error).
        what: String,
        /// Base scene.
        #[arg(long, default_value = "scenes/sweeps/quick_base.ron")]
        scene: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "docs")]
        out: PathBuf,
        /// Averaging time of each profile and lift measurement [s of simulated time].
        #[arg(long, default_value_t = 2.0)]
        average: f64,
        #[arg(long)]
        quiet: bool,
    },
    /// Write the SVG figures of a run or sweep folder.
    Plot { dir: PathBuf },
    /// Particle-steps per second on a developed state, with a breakdown by system.
    Bench {
        scene: PathBuf,
        /// Timed steps.
        #[arg(long, default_value_t = 2000)]
        steps: u64,
        /// Worker threads.
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// A run folder (or checkpoint file) of this scene to start from.
        #[arg(long)]
        from: Option<PathBuf>,
        /// Untimed warm-up before the timed steps [s of simulated time].
        #[arg(long, default_value_t = 0.0)]
        warmup: f64,
        /// Start from a smaller run's state tiled over this scene's wider box (the scaling
        /// scenes; the run folder's scene.ron says the source box). Give a warm-up.
        #[arg(long, conflicts_with = "from")]
        tile_from: Option<PathBuf>,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        /// Alternate the contact scan's prefetch off and on during the timed steps and
        /// report the time per step of each (an in-process A/B comparison; the prefetch
        /// changes no result).
        #[arg(long)]
        ab_prefetch: bool,
    },
}

fn load(path: &std::path::Path) -> Result<(scene::Scene, Vec<String>), ExitCode> {
    match scene::load(path) {
        Ok((s, _, w)) => Ok((s, w)),
        Err(e) => {
            eprintln!("{:?}", miette::Report::new(e));
            Err(ExitCode::from(2))
        }
    }
}

fn main() -> ExitCode {
    // error reports: no line wrapping, so messages stay greppable; colours only on a terminal
    let _ = miette::set_hook(Box::new(|_| {
        Box::new(
            miette::MietteHandlerOpts::new()
                .wrap_lines(false)
                .color(std::io::IsTerminal::is_terminal(&std::io::stderr()))
                .build(),
        )
    }));
    let cli = Cli::parse();
    match cli.command {
        Command::Check { scene } => {
            let (s, warnings) = match load(&scene) {
                Ok(x) => x,
                Err(c) => return c,
            };
            print!("{}", check::report(&s, &warnings));
            ExitCode::SUCCESS
        }
        Command::Lift {
            run,
            reference,
            vdv_sigma,
            json,
        } => match granlift::lift::experiment::evaluate(&run, reference.as_deref(), vdv_sigma) {
            Ok(r) => {
                if json {
                    println!("{}", serde_json::to_string_pretty(&r).unwrap_or_default());
                } else {
                    print!("{}", granlift::lift::experiment::report(&r));
                }
                let _ = granlift::output::atomic::write_atomic(
                    &run.join("lift.json"),
                    serde_json::to_string_pretty(&r)
                        .unwrap_or_default()
                        .as_bytes(),
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(1)
            }
        },
        Command::Sweep {
            sweep,
            out,
            jobs,
            threads,
            cache,
            quiet,
            plan,
        } => {
            let stem = sweep
                .file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_else(|| "sweep".into());
            let out = out.unwrap_or_else(|| PathBuf::from("runs").join(stem));
            let cores = std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1);
            let threads = threads.unwrap_or((cores / jobs.max(1)).max(1));
            let opts = granlift::app::sweep::SweepOptions {
                plan,
                out: out.clone(),
                jobs,
                threads,
                cache,
                quiet,
            };
            match granlift::app::sweep::run_sweep(&sweep, &opts) {
                Ok(rs) => {
                    if !quiet {
                        eprintln!("sweep: {} cases in {}", rs.len(), out.display());
                        print!(
                            "{}",
                            std::fs::read_to_string(out.join("sweep.csv")).unwrap_or_default()
                        );
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Report {
            what,
            scene,
            out,
            average,
            quiet,
        } => {
            if what != "speed-error" {
                eprintln!("error: unknown report `{what}`; available: speed-error");
                return ExitCode::from(2);
            }
            match granlift::app::speed_error::report(&scene, &out, average, quiet) {
                Ok(_) => {
                    println!("{}", out.join("speed-vs-error.md").display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Command::ExportLammps { scene, from, out } => {
            let (s, _) = match load(&scene) {
                Ok(x) => x,
                Err(c) => return c,
            };
            let path = granlift::output::checkpoint::path_of(&from);
            match granlift::app::export::lammps_data(&s, &path)
                .and_then(|t| std::fs::write(&out, t).map_err(|e| e.to_string()))
            {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Plot { dir } => {
            let sweep_csv = dir.join("sweep.csv");
            let res = if sweep_csv.exists() {
                let mut rs = vec![];
                if let Ok(rd) = std::fs::read_dir(&dir) {
                    for e in rd.flatten() {
                        let p = e.path();
                        if p.file_name()
                            .is_some_and(|n| n.to_string_lossy().starts_with("lift_"))
                            && let Ok(t) = std::fs::read_to_string(&p)
                            && let Ok(r) = serde_json::from_str(&t)
                        {
                            rs.push(r);
                        }
                    }
                }
                granlift::app::plot::plot_sweep(&dir, &rs)
            } else {
                granlift::app::plot::plot_run(&dir)
            };
            match res {
                Ok(files) => {
                    for f in files {
                        println!("{}", dir.join(f).display());
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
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
        } => {
            let (mut s, _) = match load(&scene) {
                Ok(x) => x,
                Err(c) => return c,
            };
            if let Some(src) = &tile_from {
                match granlift::app::tile::tiled_scene(&s, src) {
                    Ok(t) => s = t,
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                }
            }
            let pool = match thread_pool(threads) {
                Ok(p) => p,
                Err(code) => return code,
            };
            let res = pool.install(|| {
                let mut sim = granlift::app::bench::prepare(&s, from.as_deref(), warmup)?;
                drop(s);
                // the tiled particle list has done its job; keep it out of the memory figure
                sim.scene.particles = Vec::new();
                sim.scene.glued = Vec::new();
                Ok::<_, String>(granlift::app::bench::bench(&mut sim, steps, ab_prefetch))
            });
            match res {
                Ok(r) => {
                    if json {
                        println!("{}", serde_json::to_string(&r).unwrap_or_default());
                    } else {
                        print!("{}", granlift::app::bench::report(&r));
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Run {
            scene,
            out,
            duration,
            threads,
            quiet,
            resume,
            stop_after_steps,
            from,
        } => {
            let (s, warnings) = match load(&scene) {
                Ok(x) => x,
                Err(c) => return c,
            };
            if !quiet {
                for w in &warnings {
                    eprintln!("{w}");
                }
            }
            let stem = scene
                .file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_else(|| "run".into());
            let out = out.unwrap_or_else(|| PathBuf::from("runs").join(stem));
            let threads = threads.unwrap_or_else(|| {
                std::thread::available_parallelism()
                    .map(|n| n.get())
                    .unwrap_or(1)
            });
            let opts = run::RunOptions {
                out,
                duration,
                threads,
                quiet,
                resume,
                stop_after_steps,
                from,
            };
            let pool = match thread_pool(threads) {
                Ok(p) => p,
                Err(code) => return code,
            };
            match pool.install(|| run::run(s, &scene, &opts)) {
                Ok(summary) => {
                    if !quiet {
                        eprintln!("outputs in {}", opts.out.display());
                        if let (Some(h), Some(p)) = (summary.h_c_m, summary.phi_bulk) {
                            eprintln!("h_c = {h:.4} m, bulk φ = {p:.4} (time-averaged)");
                        }
                    }
                    ExitCode::SUCCESS
                }
                Err(run::RunError::Interrupted {
                    step,
                    t,
                    dir,
                    scene,
                }) => {
                    eprintln!("interrupted at step {step} (t = {t:.4} s); checkpoint written.");
                    eprintln!("resume with: granlift run {scene} --resume --out {dir}");
                    ExitCode::from(130)
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
    }
}

/// The pool (and so the step's thread team) for `threads` threads. The team's workers
/// busy-wait between the passes of a step, so more threads than cores slows a run down
/// (measured on 2 cores: 1.39e7 particle-steps/s with 2 threads, 1.0e7 with 3, 8.2e6 with 8):
/// say so, but do what was asked.
fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, ExitCode> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if threads > cores {
        eprintln!(
            "warning: {threads} threads on {cores} cores: the step's threads wait for each other \
             busily, so a run with more threads than cores is slower; --threads {cores} is faster"
        );
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| {
            eprintln!("error: cannot start {threads} threads: {e}");
            ExitCode::from(1)
        })
}
