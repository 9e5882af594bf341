//! `gridlore convert` (also `categorize`): any map into any format; a mass map
//! is categorized on the way (Eq. 8: the largest mass wins).

use super::frame_args::FrameArgs;
use super::mapfile;
use super::outputs::{ensure_not_input, read_mass_shown};
use gridlore::format::{self, Format};
use gridlore::map::categorize;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Any map; a mass map (`.npy`) is categorized.
    input: PathBuf,
    /// The categorical map, format by extension (`.map`, `.png`, `.yaml`; `.npy` gets categorical masses).
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    frame: FrameArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    ensure_not_input(&args.output, &[&args.input])?;
    Format::of(&args.output)?;
    args.frame.check()?;
    // A mass map with a progress bar (it may be gigabytes); the others as they are, one byte a cell.
    let map = if Format::of(&args.input)? == Format::Npy {
        categorize(&read_mass_shown(&args.input)?)
    } else {
        super::mapfile::read(&args.input)?
    };
    let frame = args.frame.frame_for(format::read_frame(&args.input, map.width(), map.height())?)?;
    mapfile::write(&args.output, &map, frame.as_ref(), &[&args.input])
}
