//! Command-line parsing and dispatch. Each command lives in its own file and
//! returns `miette::Result`; errors are printed here with exit code 1
//! (clap's usage errors exit with 2).

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod rules;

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
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Rules(args) => rules::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(1)
        }
    }
}
