//! `gridlore bench live MAP`: random square regions of a map changed to random
//! states, each update derived again by a live session, against a whole
//! derivation of the same map ([`gridlore::bench::live`]).

use crate::cli::mapfile;
use crate::cli::outputs::{errln, outln};
use crate::cli::program::RulesArgs;
use crate::cli::solve::parse_backend;
use gridlore::bench::live::{run as run_live, LiveBench};
use gridlore::lower::encode::card::CardEncoding;
use gridlore::session::SessionOptions;
use gridlore::solve::sat::Backend;
use miette::IntoDiagnostic;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The fused map (any format; `gridlore map-log data/logs/intel.gfs.log -o intel.npy` for the Intel map).
    map: PathBuf,
    /// Side of the square regions changed, in cells.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..))]
    size: u32,
    /// How many updates.
    #[arg(long, default_value_t = 200)]
    updates: usize,
    /// Seed of the regions and their states.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    rules: RulesArgs,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0, value_name = "N")]
    threads: usize,
    /// Cardinality encoding for count thresholds.
    #[arg(long, value_enum, default_value_t = CardEncoding::SeqCounter)]
    encoding: CardEncoding,
    /// The SAT solver under the MaxSAT loop.
    #[arg(long, value_name = "BACKEND", default_value = "cadical", value_parser = parse_backend)]
    sat: Backend,
    /// Print the result as one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> miette::Result<()> {
    let program = args.rules.load()?;
    let (map, evidence) = mapfile::read_fused(&args.map)?;
    let bench = LiveBench {
        size: args.size,
        updates: args.updates,
        seed: args.seed,
        options: SessionOptions { encoding: args.encoding, backend: args.sat, threads: args.threads },
    };
    let bar = crate::cli::progress::bar(args.updates as u64, "{wide_bar} {pos}/{len} updates");
    let r = run_live(&bench, &program, &map, evidence, &|n| bar.set_position(n as u64))?;
    bar.finish_and_clear();
    if args.json {
        outln!("{}", serde_json::to_string(&r).into_diagnostic()?)?;
        return Ok(());
    }
    let ms = |s: f64| s * 1000.0;
    outln!(
        "{} updates of {}×{} cells on a {}×{} map: median {:.1} ms, p95 {:.1} ms, max {:.1} ms \
         ({:.1} components solved again on average, {} whole)",
        r.latency.count,
        r.size,
        r.size,
        r.width,
        r.height,
        ms(r.latency.median),
        ms(r.latency.p95),
        ms(r.latency.max),
        r.resolved_mean,
        r.whole
    )?;
    outln!(
        "whole derivation {:.2} s ({:.0} × the median update); session start {:.2} s",
        r.derive_seconds,
        r.ratio,
        r.start_seconds
    )?;
    errln!("the last map derived from scratch ({:.2} s) equals the session's, bit for bit", r.final_derive_seconds);
    Ok(())
}
