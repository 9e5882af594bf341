//! `gridlore baseline`: the paper's baseline filter (majority of N8 neighbours), or with
//! `--larger-mass` the larger-mass filter (SEMANTICS §9.3).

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
    /// The larger-mass filter instead: every uncertain cell takes e or o by m(e) vs m(o) (a mass map's masses;
    /// a categorical map is left as it is).
    #[arg(long)]
    larger_mass: bool,
    #[command(flatten)]
    frame: FrameArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    ensure_not_input(&args.output, &[&args.map])?;
    gridlore::format::Format::of(&args.output)?;
    args.frame.check()?;
    let any = mapfile::read_any(&args.map)?;
    let frame = gridlore::format::read_frame(&args.map, any.width(), any.height())?;
    let frame = args.frame.frame_for(frame)?;
    let derived = if args.larger_mass {
        gridlore::eval::larger_mass::larger_mass(&any.into_mass())
    } else {
        gridlore::eval::baseline(&any.into_categorical())
    };
    mapfile::write(&args.output, &derived, frame.as_ref(), &[&args.map])
}
