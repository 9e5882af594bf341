//! `gridlore categorize`: the categorical map of a mass map (Eq. 8).

use super::frame_args::FrameArgs;
use super::mapfile;
use super::outputs::{ensure_not_input, read_mass_shown};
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
    #[command(flatten)]
    frame: FrameArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    ensure_not_input(&args.output, &[&args.input])?;
    format::Format::of(&args.output)?;
    args.frame.check()?;
    let mass = read_mass_shown(&args.input)?;
    let frame = args.frame.frame_for(format::read_frame(&args.input, mass.width(), mass.height())?)?;
    mapfile::write(&args.output, &categorize(&mass), frame.as_ref(), &[&args.input])
}
