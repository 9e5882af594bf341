//! One measured solve of a generated office map, printed as one JSON line: the
//! child's side of [`gridlore::bench::solve`], whose arguments these are.

use crate::cli::outputs::outln;
use gridlore::bench::solve::{measure, SolveCase};
use miette::IntoDiagnostic;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[arg(long)]
    pub width: u32,
    #[arg(long)]
    pub height: u32,
    #[arg(long)]
    pub wall_len: u32,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long)]
    pub no_decompose: bool,
    #[arg(long)]
    pub timeout: Option<f64>,
    /// The SAT back-end.
    #[arg(long, default_value = "cadical", value_parser = crate::cli::solve::parse_backend)]
    pub sat: gridlore::solve::sat::Backend,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Derive tile by tile, tiles of this side (0: the whole map).
    #[arg(long, default_value_t = 0)]
    pub tile: u32,
    /// Also write the WCNF (old format) here, for an external solver.
    #[arg(long)]
    pub wcnf: Option<PathBuf>,
}

pub fn run(args: Args) -> miette::Result<()> {
    let case = SolveCase {
        width: args.width,
        height: args.height,
        wall_len: args.wall_len,
        seed: args.seed,
        decompose: !args.no_decompose,
        timeout: crate::cli::solve::timeout_of("--timeout", args.timeout)?,
        backend: args.sat,
        threads: args.threads,
        tile: args.tile,
    };
    let measured = measure(&case, args.wcnf.as_deref())?;
    outln!("{}", serde_json::to_string(&measured).into_diagnostic()?)?;
    Ok(())
}
