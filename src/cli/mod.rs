//! Command-line parsing and dispatch. Each command lives in its own file and
//! returns `miette::Result`; errors are printed here with exit code 1
//! (clap's usage errors exit with 2).

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod align;
mod bench;
mod categorize;
mod convert;
mod fuse;
mod info;
mod map_log;
mod outputs;
mod render;
mod rules;
mod sensor_args;
mod simulate;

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
    /// Run a benchmark.
    Bench(bench::Args),
    /// Build the evidential map of a CARMEN laser log with known poses.
    MapLog(map_log::Args),
    /// Simulate a robot in a floor plan: its evidential map and the ground truth.
    Simulate(simulate::Args),
    /// Align a floor plan to a map: the estimated ground truth in the map's frame.
    Align(align::Args),
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Rules(args) => rules::run(args),
        Command::Fuse(args) => fuse::run(args),
        Command::Categorize(args) => categorize::run(args),
        Command::Convert(args) => convert::run(args),
        Command::Render(args) => render::run(args),
        Command::Info(args) => info::run(args),
        Command::Bench(args) => bench::run(args),
        Command::MapLog(args) => map_log::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Align(args) => align::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(1)
        }
    }
}
