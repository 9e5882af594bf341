//! `gridlore eval`: the paper's quality criteria of a derived map.

use super::mapfile;
use super::outputs::outln;
use gridlore::eval::metrics;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The fused input map Y.
    #[arg(long)]
    input: PathBuf,
    /// The derived map D.
    #[arg(long)]
    derived: PathBuf,
    /// The ground-truth map GT.
    #[arg(long)]
    truth: PathBuf,
    /// Print one JSON object (fractions in [0,1], null where undefined).
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> miette::Result<()> {
    let input = mapfile::read(&args.input)?;
    let derived = mapfile::read(&args.derived)?;
    let truth = mapfile::read(&args.truth)?;
    let m = metrics::evaluate(&input, &derived, &truth)?;
    if args.json {
        let text = serde_json::to_string(&m).map_err(|e| miette::miette!("{e}"))?;
        outln!("{text}")?;
        return Ok(());
    }
    outln!("{} cells evaluated (input Θ or ∅, ground truth e or o)", m.uncertain)?;
    for (name, value) in m.named() {
        let shown = value.map_or_else(|| "undefined".to_owned(), |v| format!("{:.1} %", v * 100.0));
        outln!("{name:>5}  {shown}")?;
    }
    Ok(())
}
