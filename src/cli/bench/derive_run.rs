//! One derivation of `bench office` / `bench intel` in a child process, so that
//! its time and peak memory are its own: the child's side of
//! [`gridlore::bench::isolated`], whose arguments these are.

use crate::cli::outputs::{ensure_not_input, outln};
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
    ensure_not_input(&args.output, &[&args.input])?;
    let overrides = (!args.baseline).then_some(args.set.as_slice());
    let line = gridlore::bench::isolated::derive_in_child(&args.input, &args.output, overrides)?;
    outln!("{line}")?;
    Ok(())
}
