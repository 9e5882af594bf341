//! `gridlore info`: size, frame and state fractions of a map; a bag's topics, types, counts and time span.

use super::outputs::outln;
use gridlore::format::{self, AnyMap};
use gridlore::map::{Fractions, MapFrame};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Any map file (a mass map is categorized for the fractions), or a bag.
    input: PathBuf,
    /// Print `{"width": W, "height": H, "fractions": {...}, "frame": {...} or null}`; for a bag
    /// `{"bag": PATH, "topics": [{"name", "type", "count", "start", "end"}], "start", "end"}` (seconds).
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> miette::Result<()> {
    if gridlore::format::bag::is_bag(&args.input) {
        return bag_info(&args);
    }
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

/// The topics of a bag.
fn bag_info(args: &Args) -> miette::Result<()> {
    let topics = gridlore::format::bag::topics(&args.input)?;
    let seconds = |ns: i64| ns as f64 / 1e9;
    let start = topics.iter().filter_map(|t| t.span.map(|s| s.0)).min();
    let end = topics.iter().filter_map(|t| t.span.map(|s| s.1)).max();
    if args.json {
        let list: Vec<serde_json::Value> = topics
            .iter()
            .map(|t| {
                serde_json::json!({
                    "name": t.name,
                    "type": t.type_name,
                    "count": t.count,
                    "start": t.span.map(|s| seconds(s.0)),
                    "end": t.span.map(|s| seconds(s.1)),
                })
            })
            .collect();
        let json = serde_json::json!({
            "bag": args.input.display().to_string(),
            "topics": list,
            "start": start.map(seconds),
            "end": end.map(seconds),
        });
        outln!("{}", serde_json::to_string(&json).unwrap_or_default())?;
        return Ok(());
    }
    let total: u64 = topics.iter().map(|t| t.count).sum();
    outln!("{}: bag, {} topics, {total} messages", args.input.display(), topics.len())?;
    if let (Some(a), Some(b)) = (start, end) {
        outln!("time      {:.3} s to {:.3} s ({:.3} s)", seconds(a), seconds(b), seconds(b - a))?;
    }
    let width = topics.iter().map(|t| t.name.chars().count()).max().unwrap_or(0);
    let type_width = topics.iter().map(|t| t.type_name.chars().count()).max().unwrap_or(0);
    for t in &topics {
        outln!("{:<width$}  {:<type_width$}  {:>8} messages", t.name, t.type_name, t.count)?;
    }
    Ok(())
}
