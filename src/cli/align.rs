//! `gridlore align --plan PLAN.png --map MAP -o TRUTH.map`: estimated ground truth for a
//! real map from a floor plan aligned to it.

use super::outputs::errln;
use super::outputs::{ensure_outputs, print_warnings};
use gridlore::format::{self, picture};
use gridlore::mapping::align::{align_plan, AlignOptions, NoWalls};
use gridlore::mapping::plan::{load_plan, PlanStyle};
use gridlore::render::categorical_image;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The floor plan (white free, dark walls, light grey outside).
    #[arg(long)]
    plan: PathBuf,
    /// The map to align to (any categorical or mass map).
    #[arg(long)]
    map: PathBuf,
    /// The ground truth to write, in the map's frame.
    #[arg(short, long)]
    output: PathBuf,
    /// A picture of the truth (default: the output with `.png`, unless the output is a `.png` itself).
    #[arg(long)]
    picture: Option<PathBuf>,
    /// Do not try mirrored plans.
    #[arg(long)]
    no_mirror: bool,
}

pub fn run(args: Args) -> miette::Result<()> {
    // A `.png` output is its own picture, unless another one is asked for.
    let default_picture = (format::Format::of(&args.output).ok() != Some(format::Format::Picture))
        .then(|| args.output.with_extension("png"));
    let picture_path = args.picture.clone().or(default_picture);
    let mut outputs: Vec<&std::path::Path> = vec![&args.output];
    outputs.extend(picture_path.as_deref());
    ensure_outputs(&outputs, &[&args.plan, &args.map])?;
    format::Format::of(&args.output)?;
    let plan = load_plan(&args.plan, &PlanStyle::default())?;
    let map = super::mapfile::read_any(&args.map)?.into_categorical();
    let frame = format::read_frame(&args.map, map.width(), map.height())?;
    let options = AlignOptions { allow_mirror: !args.no_mirror, ..AlignOptions::default() };
    let found = align_plan(&plan, &map, &options).ok_or(NoWalls)?;
    print_warnings(&format::write_categorical(&args.output, &found.truth, frame.as_ref())?);
    if let Some(path) = &picture_path {
        picture::write_png(path, &categorical_image(&found.truth, 1))?;
    }
    let t = found.transform;
    errln!(
        "plan → map: scale {:.4} cells/pixel, rotation {:.2}°{}, translation ({:.1}, {:.1}) cells; chamfer {:.2} cells; \
         agreement {:.1} % of the map's fixed cells",
        t.scale,
        t.rotation.to_degrees().rem_euclid(360.0),
        if t.mirror { ", mirrored" } else { "" },
        t.translation[0],
        t.translation[1],
        found.cost,
        100.0 * found.agreement
    );
    Ok(())
}
