//! `gridlore convert`: a categorical map from one format into another.

use super::frame_args::FrameArgs;
use super::mapfile;
use super::outputs::ensure_not_input;
use gridlore::format;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Any map (a mass map is categorized).
    input: PathBuf,
    /// The output map, format by extension (`.map`, `.png`, `.yaml`, `.npy`).
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    frame: FrameArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    ensure_not_input(&args.output, &[&args.input])?;
    format::Format::of(&args.output)?;
    args.frame.check()?;
    let (map, frame) = mapfile::read_with_frame(&args.input)?;
    let frame = args.frame.frame_for(frame)?;
    mapfile::write(&args.output, &map, frame.as_ref(), &[&args.input])
}
