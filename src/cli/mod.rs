//! Command-line parsing and dispatch. Each command lives in its own file and
//! returns `miette::Result`; errors are printed here with exit code 1
//! (clap's usage errors exit with 2).

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod check;
mod program;
mod baseline;
mod bench;
mod categorize;
mod convert;
mod eval;
mod fuse;
mod info;
mod mapfile;
mod outputs;
mod render;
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
    /// Fuse mass maps with the conjunctive rule: `fuse A.npy B.npy -o F.npy`.
    Fuse(fuse::Args),
    /// Convert a mass map to a categorical map (largest mass wins).
    Categorize(categorize::Args),
    /// Convert a categorical map between formats (.map, .png, .yaml, .npy).
    Convert(convert::Args),
    /// Draw a categorical or mass map as a PNG picture.
    Render(render::Args),
    /// Print a map's size and the fractions of its cell states.
    Info(info::Args),
    /// Quality criteria of a derived map against the ground truth (CorD, ACC, ...).
    Eval(eval::Args),
    /// The paper's baseline filter: each uncertain cell takes its neighbours' majority state.
    Baseline(baseline::Args),
    /// Run a benchmark.
    Bench(bench::Args),
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Rules(args) => rules::run(args),
        Command::Check(args) => check::run(args),
        Command::Show(args) => show::run(args),
        Command::Fuse(args) => fuse::run(args),
        Command::Categorize(args) => categorize::run(args),
        Command::Convert(args) => convert::run(args),
        Command::Render(args) => render::run(args),
        Command::Info(args) => info::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Baseline(args) => baseline::run(args),
        Command::Bench(args) => bench::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(1)
        }
    }
}
