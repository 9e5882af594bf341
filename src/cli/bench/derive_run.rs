//! One derivation of a real-map benchmark (`bench office`, `bench intel`) in
//! a child process, so that its time and peak memory are its own and no
//! allocator keeps memory from an earlier configuration: reads a `.map`,
//! derives it with the baseline or the built-in office rules, writes the
//! derived `.map` and prints its [`gridlore::eval::Measurement`] as one JSON line.

use super::solver;
use crate::cli::mapfile;
use crate::cli::outputs::outln;
use gridlore::eval::{measure, Baseline, Method};
use miette::miette;
use std::path::PathBuf;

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

pub fn run(args: Args) -> miette::Result<()> {
    let input = mapfile::read(&args.input)?;
    let method: Box<dyn Method> = if args.baseline { Box::new(Baseline) } else { solver::bk("BK", &args.set)? };
    let (derived, measured) = measure(method.as_ref(), &input).map_err(|e| miette!("{e}"))?;
    mapfile::write(&args.output, &derived, None, &[&args.input])?;
    outln!("{}", serde_json::to_string(&measured).map_err(|e| miette!("{e}"))?)?;
    Ok(())
}
