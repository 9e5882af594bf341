//! Command-line parsing and dispatch. Each command lives in its own file and
//! returns `miette::Result`; errors are printed here with exit code 1
//! (clap's usage errors exit with 2).

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod check;
mod program;
mod rules;
mod show;

#[derive(Parser)]
#[command(
    name = "gridlore",
    version,
    about = "Expert rules over evidential occupancy grid maps, solved exactly by MaxSAT"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the built-in rule program (the paper's four office rules).
    Rules(rules::Args),
    /// Check a rule program and report every error and warning.
    Check(check::Args),
    /// Print a checked rule program as the grounder sees it.
    Show(show::Args),
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Rules(args) => rules::run(args),
        Command::Check(args) => check::run(args),
        Command::Show(args) => show::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(1)
        }
    }
}
