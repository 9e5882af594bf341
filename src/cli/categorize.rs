//! `gridlore categorize`: the categorical map of a mass map (Eq. 8).

use super::outputs::{ensure_not_input, print_warnings, read_mass_shown};
use gridlore::format;
use gridlore::map::categorize;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A mass map (`.npy`) or any map.
    input: PathBuf,
    /// The categorical map (`.map`, `.png`, `.yaml`; `.npy` gets categorical masses).
    #[arg(short, long)]
    output: PathBuf,
}

pub fn run(args: Args) -> miette::Result<()> {
    ensure_not_input(&args.output, &[&args.input])?;
    format::Format::of(&args.output)?;
    let map = categorize(&read_mass_shown(&args.input)?);
    print_warnings(&format::write_categorical(&args.output, &map)?);
    Ok(())
}
