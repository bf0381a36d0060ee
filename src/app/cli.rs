//! The command line's grammar (clap): the commands, their arguments and help texts.
//! `main.rs` parses it; [`crate::app::commands::execute`] carries a command out.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "granlift",
    version,
    about = "DEM simulator for dense granular flows"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// What `run`, `check`, `bench` and `sweep` may change in the scene they read.
#[derive(Args, Debug, Clone, Default)]
pub struct SceneArgs {
    /// Change one field of the scene, e.g. `--set time.dt=5e-6`, `--set
    /// contact.normal=Hooke(k_n:2e5)`, `--set species[1].density=3000`: a dotted path with
    /// list indices and a RON value, typed and validated like the file; repeatable, applied
    /// in order. For `sweep`, keys starting `sweep.` change the sweep file, the others the
    /// base scene.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Accept a scene whose estimated memory exceeds this machine's available memory.
    #[arg(long)]
    pub allow_large: bool,
}

impl SceneArgs {
    /// The scene-loading options these arguments ask for.
    pub fn load_options(&self) -> crate::scene::LoadOptions {
        crate::scene::LoadOptions {
            sets: self.set.clone(),
            allow_large: self.allow_large,
        }
    }
}

// parsed once per process: the size of the largest variant (`sweep`, with its SLURM options)
// costs nothing worth boxing for
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand)]
pub enum Command {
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
        #[arg(long, conflicts_with = "force")]
        resume: bool,
        /// Replace a run already in the output folder: delete granlift's outputs there
        /// (results, checkpoint, frames, figures; other files are kept), then run afresh.
        /// Without it a folder that holds a run is refused.
        #[arg(long)]
        force: bool,
        /// Stop with a checkpoint after this many steps (testing the resume path).
        #[arg(long, hide = true)]
        stop_after_steps: Option<u64>,
        /// Start from the final state of another run (its folder or checkpoint file).
        #[arg(long)]
        from: Option<PathBuf>,
        /// Start from a smaller intruder-free run's state tiled over this scene's wider box
        /// (e.g. scenes/scaling/chute_64k.ron from a developed chute25 run): the particles'
        /// positions and velocities replicated, contact histories not; time starts at 0 and
        /// there is no settling. Give the same option again with `--resume`.
        #[arg(long, conflicts_with = "from")]
        tile_from: Option<PathBuf>,
        #[command(flatten)]
        args: SceneArgs,
    },
    /// Validate a scene and print its derived numbers; runs nothing.
    Check {
        scene: PathBuf,
        #[command(flatten)]
        args: SceneArgs,
    },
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
        /// SLURM: submit, status, and the entries of the batch scripts.
        #[command(flatten)]
        slurm: crate::app::slurm_args::SlurmArgs,
        #[command(flatten)]
        args: SceneArgs,
    },
    /// Write a run's state (checkpoint) as a LAMMPS data file (atom_style sphere, SI units):
    /// `export-lammps SCENE RUN OUT`, or the scene's initial state: `export-lammps SCENE
    /// --initial OUT`. Ids 1-based; types 1 mobile, 2 glued, 3 intruder.
    ExportLammps {
        scene: PathBuf,
        /// A run folder or checkpoint file (with --initial: the data file to write).
        #[arg(value_name = "RUN")]
        from: PathBuf,
        /// The data file to write.
        out: Option<PathBuf>,
        /// Export the state the scene starts from (as `run` builds it) instead of a run's.
        #[arg(long)]
        initial: bool,
    },
    /// Make a scene from a LAMMPS data file (atom_style sphere, plain or .gz, with or without
    /// Velocities): the template's settings with the file's atoms as particles.
    ImportLammps {
        /// The LAMMPS data file (as `write_data` writes it).
        data: PathBuf,
        /// The scene whose species, contact law, time and outputs the new scene takes.
        #[arg(long)]
        template: PathBuf,
        /// The scene file to write.
        #[arg(long)]
        out: PathBuf,
        /// Atom type to species: `TYPE=SPECIES` (mobile) or `TYPE=SPECIES:glued`; one per
        /// atom type in the file.
        #[arg(long = "type", value_name = "TYPE=SPECIES[:glued]")]
        types: Vec<String>,
        /// Replace OUT if it exists.
        #[arg(long)]
        force: bool,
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
        /// Averaging time of each profile measurement [s of simulated time].
        #[arg(long, default_value_t = 2.0)]
        average: f64,
        /// Averaging time of each lift measurement [s] (default: `--average`).
        #[arg(long)]
        lift_average: Option<f64>,
        /// The intruder sizes d_I/d_p of the lift columns, comma-separated.
        #[arg(long, value_delimiter = ',', default_values_t = [2.0, 8.0])]
        lift_sizes: Vec<f64>,
        #[arg(long)]
        quiet: bool,
    },
    /// Write the SVG figures of a run or sweep folder.
    Plot { dir: PathBuf },
    /// Is a run's flow steady: window means of mean u_x and kinetic energy from its
    /// thermo.csv with their SEs, and the drift per second from each window on (writes
    /// RUN/steady.csv).
    Steady {
        /// The run folder (its thermo.csv).
        run: PathBuf,
        /// Start of the first window [s] (default: the first thermo row).
        #[arg(long)]
        from: Option<f64>,
        /// Window length [s]; many correlation times, and at least 32 thermo rows.
        #[arg(long, default_value_t = 5.0)]
        window: f64,
    },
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
        /// The contact kernel: `auto` (the widest SIMD this CPU has: avx512f, avx2) or
        /// `scalar` (the baseline). All give the same bits; for speed measurements.
        #[arg(long, value_enum, default_value_t = Kernel::Auto)]
        kernel: Kernel,
        /// The contact scan's partner prefetch: `auto` (on when one thread's share of the hot
        /// arrays exceeds 4 L2 caches), `on` or `off`. Changes no result; for measurements.
        #[arg(long, value_enum, default_value_t = Switch::Auto, conflicts_with = "ab_prefetch")]
        prefetch: Switch,
        #[command(flatten)]
        args: SceneArgs,
    },
}

/// `bench --kernel`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Kernel {
    Auto,
    Scalar,
}

/// An `auto|on|off` switch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    Auto,
    On,
    Off,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// clap's own consistency checks of the grammar (duplicate names, conflicts that name
    /// unknown arguments, defaults that do not parse), which otherwise fire only when the
    /// broken command is used.
    #[test]
    fn the_grammar_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn bench_defaults_to_one_thread_and_2000_steps() {
        let c = Cli::try_parse_from(["granlift", "bench", "s.ron"]).unwrap();
        match c.command {
            Command::Bench { steps, threads, .. } => assert_eq!((steps, threads), (2000, 1)),
            _ => panic!("not bench"),
        }
    }

    #[test]
    fn force_conflicts_with_resume() {
        let e = Cli::try_parse_from(["granlift", "run", "s.ron", "--force", "--resume"]);
        assert!(e.is_err());
        let c = Cli::try_parse_from(["granlift", "run", "s.ron", "--force"]).unwrap();
        assert!(matches!(c.command, Command::Run { force: true, .. }));
    }

    #[test]
    fn set_is_repeatable_on_every_scene_command() {
        for cmd in ["run", "check", "bench", "sweep"] {
            let c = Cli::try_parse_from([
                "granlift",
                cmd,
                "s.ron",
                "--set",
                "time.dt=5e-6",
                "--set",
                "species[1].density=3000",
                "--allow-large",
            ])
            .unwrap();
            let args = match c.command {
                Command::Run { args, .. }
                | Command::Check { args, .. }
                | Command::Bench { args, .. }
                | Command::Sweep { args, .. } => args,
                _ => panic!("{cmd}"),
            };
            assert_eq!(args.set, ["time.dt=5e-6", "species[1].density=3000"]);
            assert!(args.allow_large);
        }
    }

    #[test]
    fn tile_from_conflicts_with_from() {
        let e = Cli::try_parse_from([
            "granlift",
            "bench",
            "s.ron",
            "--from",
            "a",
            "--tile-from",
            "b",
        ]);
        assert!(e.is_err());
    }
}
