//! `gridlore fuse`: combine mass maps with the conjunctive rule.

use super::mapfile;
use super::outputs::{ensure_not_input, read_mass_shown};
use gridlore::format::Format;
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
}

pub fn run(args: Args) -> miette::Result<()> {
    let inputs: Vec<&std::path::Path> = args.inputs.iter().map(PathBuf::as_path).collect();
    ensure_not_input(&args.output, &inputs)?;
    Format::of(&args.output)?;
    let mut fusion = Fusion::new();
    for path in &args.inputs {
        fusion.add(path, read_mass_shown(path)?)?;
    }
    let Some(fused) = fusion.finish() else {
        return Ok(());
    };
    mapfile::write_mass(&args.output, &fused, &inputs)
}
