//! `gridlore baseline`: the paper's baseline filter (majority of N8 neighbours).

use super::mapfile;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The fused input map Y.
    map: PathBuf,
    /// Where to write the derived map.
    #[arg(short, long)]
    output: PathBuf,
}

pub fn run(args: Args) -> miette::Result<()> {
    let input = mapfile::read(&args.map)?;
    let derived = gridlore::eval::baseline(&input);
    mapfile::write(&args.output, &derived, &[&args.map])
}
