//! `gridlore info`: size and state fractions of a map.

use gridlore::format::{self, AnyMap};
use gridlore::map::Fractions;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Any map file (a mass map is categorized for the fractions).
    input: PathBuf,
    /// Print `{"width": W, "height": H, "fractions": {...}}`.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> miette::Result<()> {
    let map = format::read_map(&args.input)?;
    let kind = match map {
        AnyMap::Categorical(_) => "categorical map",
        AnyMap::Mass(_) => "mass map (fractions after categorical conversion)",
    };
    let (w, h) = (map.width(), map.height());
    let f = map.into_categorical().fractions();
    if args.json {
        println!("{}", json(w, h, &f));
    } else {
        println!("{}: {kind}", args.input.display());
        println!("size      {w} × {h} = {} cells", w as u64 * h as u64);
        for (name, v) in [
            ("empty", f.empty),
            ("occupied", f.occupied),
            ("unknown", f.unknown),
            ("conflict", f.conflict),
        ] {
            println!("{name:<9} {:6.2} %", v * 100.0);
        }
        println!("uncertain {:6.2} %", (f.unknown + f.conflict) * 100.0);
    }
    Ok(())
}

/// The JSON line, keys in the documented order.
fn json(w: u32, h: u32, f: &Fractions) -> String {
    let n = |v: f64| serde_json::Value::from(v).to_string();
    format!(
        "{{\"width\": {w}, \"height\": {h}, \"fractions\": {{\"empty\": {}, \"occupied\": {}, \"unknown\": {}, \"conflict\": {}}}}}",
        n(f.empty),
        n(f.occupied),
        n(f.unknown),
        n(f.conflict)
    )
}
