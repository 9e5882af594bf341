//! `gridlore convert` (also `categorize`): any map into any format; a mass map
//! is categorized on the way (Eq. 8: the largest mass wins).

use super::frame_args::FrameArgs;
use super::mapfile;
use super::outputs::{ensure_not_input, read_categorical_shown};
use gridlore::format::{self, Format};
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
    // A `.npy` with a progress bar (it may be gigabytes), categorized as it is read.
    let map = read_categorical_shown(&args.input)?;
    let frame = args.frame.frame_for(format::read_frame(&args.input, map.width(), map.height())?)?;
    mapfile::write(&args.output, &map, frame.as_ref(), &[&args.input])
}
