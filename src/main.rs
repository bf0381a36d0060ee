//! The granlift command line: parse the arguments, carry out the command
//! ([`granlift::app::commands::execute`]: load the scene, build and run the schedule,
//! report), print what failed and exit with its status.

use clap::Parser;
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
    match commands::execute(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            if let Some(m) = f.message {
                eprintln!("{m}");
            }
            ExitCode::from(f.code)
        }
    }
}
