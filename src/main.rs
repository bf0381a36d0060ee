//! The granlift command line: parse the arguments, carry out the command
//! ([`granlift::app::commands::execute`]: load the scene, build and run the schedule,
//! report), print what failed and exit with its status.

use clap::{CommandFactory, FromArgMatches};
use granlift::app::cli::Cli;
use granlift::app::commands;
use std::process::ExitCode;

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
    // `--version`/`-V`: the version with the provenance outputs record (commit, rustc, SIMD
    // path, threads, CPU); clap wants 'static text, and this is built once per process
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let version: &'static str = Box::leak(
        granlift::output::provenance::Provenance::with_threads(threads)
            .version_text()
            .into_boxed_str(),
    );
    let matches = Cli::command()
        .version(version)
        .long_version(version)
        .get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    match commands::execute(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            if let Some(m) = f.message {
                eprintln!("{m}");
            }
            ExitCode::from(f.code)
        }
    }
}
