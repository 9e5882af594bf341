//! `gridlore bench io`: map I/O throughput ([`gridlore::bench::io`]).

use crate::cli::outputs::{out, progress};
use gridlore::bench::io;
use gridlore::format::output::ScratchDir;
use miette::{Context, IntoDiagnostic};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Side of the square map in cells (10000 means 3.2 GB per map file).
    #[arg(long, default_value_t = 4000, value_parser = clap::value_parser!(u32).range(1..=30_000))]
    size: u32,
    /// Repetitions; medians are reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    runs: u32,
    /// Folder for the temporary files (default: the system's temp folder).
    #[arg(long)]
    dir: Option<PathBuf>,
}

pub fn run(args: Args) -> miette::Result<()> {
    let base = args.dir.clone().unwrap_or_else(std::env::temp_dir);
    // Removed however the run ends: returned errors, panics (unwinding) and signals.
    let dir = ScratchDir::new_in(&base, "gridlore-bench")
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot create a folder in `{}`", base.display()))?;
    let bar = progress("generating two mass maps".into());
    let files = io::prepare(dir.path(), args.size)?;
    bar.finish_and_clear();
    let mut times = Vec::new();
    for run in 1..=args.runs {
        let bar = progress(format!("run {run} of {}", args.runs));
        times.push(io::run_once(&files)?);
        bar.finish_and_clear();
    }
    out!("{}", io::report(args.size, rayon::current_num_threads(), &times))?;
    Ok(())
}
