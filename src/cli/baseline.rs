//! `gridlore baseline`: the paper's baseline filter (majority of N8 neighbours).

use super::frame_args::FrameArgs;
use super::mapfile;
use super::outputs::ensure_not_input;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The fused input map Y.
    map: PathBuf,
    /// Where to write the derived map.
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    frame: FrameArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    ensure_not_input(&args.output, &[&args.map])?;
    gridlore::format::Format::of(&args.output)?;
    args.frame.check()?;
    let (input, frame) = mapfile::read_with_frame(&args.map)?;
    let frame = args.frame.frame_for(frame)?;
    let derived = gridlore::eval::baseline(&input);
    mapfile::write(&args.output, &derived, frame.as_ref(), &[&args.map])
}
