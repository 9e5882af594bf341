//! `gridlore fuse`: combine mass maps with the conjunctive rule.

use super::frame_args::{common_frame, FrameArgs};
use super::mapfile;
use super::outputs::{ensure_not_input, read_mass_shown};
use gridlore::format::{self, Format};
use gridlore::map::Fusion;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Mass maps to fuse (`.npy`; categorical formats count as categorical masses).
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// The fused map: `.npy` keeps the masses, other formats get the categorical map.
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    frame: FrameArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    let inputs: Vec<&std::path::Path> = args.inputs.iter().map(PathBuf::as_path).collect();
    ensure_not_input(&args.output, &inputs)?;
    Format::of(&args.output)?;
    args.frame.check()?;
    let mut fusion = Fusion::new();
    let mut frames = Vec::with_capacity(inputs.len());
    for &path in &inputs {
        let map = read_mass_shown(path)?;
        frames.push((path, format::read_frame(path, map.width(), map.height())?));
        fusion.add(path, map)?;
    }
    let frame = args.frame.frame_for(common_frame(&frames)?)?;
    let Some(fused) = fusion.finish() else {
        return Ok(());
    };
    mapfile::write_mass(&args.output, &fused, frame.as_ref(), &inputs)
}
