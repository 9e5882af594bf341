//! `gridlore convert`: a categorical map from one format into another.

use super::outputs::{ensure_not_input, print_warnings};
use gridlore::format;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Any map (a mass map is categorized).
    input: PathBuf,
    /// The output map, format by extension (`.map`, `.png`, `.yaml`, `.npy`).
    #[arg(short, long)]
    output: PathBuf,
}

pub fn run(args: Args) -> miette::Result<()> {
    ensure_not_input(&args.output, &[&args.input])?;
    format::Format::of(&args.output)?;
    let map = format::read_categorical(&args.input)?;
    print_warnings(&format::write_categorical(&args.output, &map)?);
    Ok(())
}
