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
    #[derive(serde::Serialize)]
    struct Info<'a> {
        width: u32,
        height: u32,
        fractions: FractionsJson,
        frame: Option<FrameJson<'a>>,
    }
    #[derive(serde::Serialize)]
    struct FractionsJson {
        empty: f64,
        occupied: f64,
        unknown: f64,
        conflict: f64,
    }
    #[derive(serde::Serialize)]
    struct FrameJson<'a> {
        resolution: f64,
        origin: &'a [f64; 3],
    }
    let info = Info {
        width: w,
        height: h,
        fractions: FractionsJson { empty: f.empty, occupied: f.occupied, unknown: f.unknown, conflict: f.conflict },
        frame: frame.map(|fr| FrameJson { resolution: fr.resolution, origin: &fr.origin }),
    };
    serde_json::to_string(&info).unwrap_or_default()
}
