//! One derivation of a real-map benchmark (`bench office`, `bench intel`) in
//! a child process, so that its time and peak memory are its own and no
//! allocator keeps memory from an earlier configuration: reads a `.map`,
//! derives it with the baseline or the built-in office rules, writes the
//! derived `.map` and prints one JSON line ([`Measured`]).

use super::solver;
use crate::cli::mapfile;
use gridlore::eval::{memory, Baseline, Method};
use miette::miette;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    #[arg(long)]
    pub input: PathBuf,
    #[arg(long)]
    pub output: PathBuf,
    /// The baseline filter instead of the rules.
    #[arg(long)]
    pub baseline: bool,
    #[arg(long = "set", value_name = "K=V", value_parser = super::parse_override)]
    pub set: Vec<(String, String)>,
}

/// What the child prints: the derivation's seconds, the process's peak RSS
/// during it and how far the derivation raised it, in bytes.
#[derive(serde::Serialize, serde::Deserialize, Clone, Copy, Debug)]
pub struct Measured {
    pub seconds: f64,
    pub peak_rss: Option<u64>,
    pub increase: Option<u64>,
    pub reset: bool,
}

pub fn run(args: Args) -> miette::Result<()> {
    let input = mapfile::read(&args.input)?;
    let method: Box<dyn Method> = if args.baseline { Box::new(Baseline) } else { solver::bk("BK", &args.set)? };
    let probe = memory::start();
    let started = Instant::now();
    let derived = method.derive(&input).map_err(|e| miette!("{e}"))?;
    let seconds = started.elapsed().as_secs_f64();
    let m = probe.finish();
    mapfile::write(&args.output, &derived, &[&args.input])?;
    let line = Measured { seconds, peak_rss: m.peak_rss, increase: m.increase, reset: m.reset };
    println!("{}", serde_json::to_string(&line).map_err(|e| miette!("{e}"))?);
    Ok(())
}
