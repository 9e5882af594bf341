//! `gridlore info`: size, frame and state fractions of a map.

use super::outputs::outln;
use gridlore::format::{self, AnyMap};
use gridlore::map::{Fractions, MapFrame};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Any map file (a mass map is categorized for the fractions).
    input: PathBuf,
    /// Print `{"width": W, "height": H, "fractions": {...}, "frame": {...} or null}`.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> miette::Result<()> {
    let map = super::mapfile::read_any(&args.input)?;
    let kind = match map {
        AnyMap::Categorical(_) => "categorical map",
        AnyMap::Mass(_) => "mass map (fractions after categorical conversion)",
    };
    let (w, h) = (map.width(), map.height());
    let frame = format::read_frame(&args.input, w, h)?;
    let f = map.into_categorical().fractions();
    if args.json {
        outln!("{}", json(w, h, &f, frame.as_ref()))?;
    } else {
        outln!("{}: {kind}", args.input.display())?;
        outln!("size      {w} × {h} = {} cells", w as u64 * h as u64)?;
        if let Some(MapFrame { resolution, origin: [x, y, yaw] }) = frame {
            outln!("frame     {resolution} m cells, origin ({x}, {y}), yaw {yaw} rad")?;
        }
        for (name, v) in
            [("empty", f.empty), ("occupied", f.occupied), ("unknown", f.unknown), ("conflict", f.conflict)]
        {
            outln!("{name:<9} {:6.2} %", v * 100.0)?;
        }
        outln!("uncertain {:6.2} %", (f.unknown + f.conflict) * 100.0)?;
    }
    Ok(())
}

/// The JSON line, keys in the documented order.
fn json(w: u32, h: u32, f: &Fractions, frame: Option<&MapFrame>) -> String {
    let n = |v: f64| serde_json::Value::from(v).to_string();
    let frame = frame.map_or("null".to_string(), |fr| {
        format!(
            "{{\"resolution\": {}, \"origin\": [{}, {}, {}]}}",
            n(fr.resolution),
            n(fr.origin[0]),
            n(fr.origin[1]),
            n(fr.origin[2])
        )
    });
    format!(
        "{{\"width\": {w}, \"height\": {h}, \"fractions\": {{\"empty\": {}, \"occupied\": {}, \"unknown\": {}, \"conflict\": {}}}, \"frame\": {frame}}}",
        n(f.empty),
        n(f.occupied),
        n(f.unknown),
        n(f.conflict)
    )
}
