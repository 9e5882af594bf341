//! `gridlore render`: a PNG picture of a categorical or mass map.

use super::outputs::ensure_not_input;
use gridlore::format::{picture, AnyMap};
use gridlore::render::{categorical_image, legend, mass_image, mass_notes};
use miette::Diagnostic;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Any map file.
    input: PathBuf,
    /// The picture (`.png`).
    #[arg(short, long)]
    output: PathBuf,
    /// Pixels per cell side (mass maps show four mass bars per cell from 4 on).
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=64))]
    scale: u32,
    /// Leave out the legend strip under the picture (the states' colours, how masses are drawn).
    #[arg(long)]
    no_legend: bool,
}

#[derive(Debug, thiserror::Error, Diagnostic)]
#[error("`{}`: pictures are written as PNG", .0.display())]
#[diagnostic(code(gridlore::cli::render_not_png), help("name the output `….png`, or `png:-` for standard output"))]
struct NotPng(PathBuf);

#[derive(Debug, thiserror::Error, Diagnostic)]
#[error("a {width}×{height} map at scale {scale} is too large a picture")]
#[diagnostic(code(gridlore::cli::render_too_large), help("lower `--scale`"))]
struct TooLarge {
    width: u32,
    height: u32,
    scale: u32,
}

/// Pictures above this many pixels are refused rather than exhausting memory.
const MAX_PIXELS: u64 = 1 << 30;

pub fn run(args: Args) -> miette::Result<()> {
    ensure_png(&args.output)?;
    ensure_not_input(&args.output, &[&args.input])?;
    let map = super::mapfile::read_any(&args.input)?;
    write_picture(&args.output, &map, args.scale, !args.no_legend)
}

/// Refuses a picture of a `width` × `height` map at `scale` that would exhaust memory.
pub fn ensure_drawable(width: u32, height: u32, scale: u32) -> miette::Result<()> {
    let pixels = u64::from(width) * u64::from(height) * u64::from(scale).pow(2);
    if pixels > MAX_PIXELS || u64::from(width) * u64::from(scale) > u64::from(u32::MAX) {
        return Err(TooLarge { width, height, scale }.into());
    }
    Ok(())
}

/// Refuses a picture output that is not a PNG (before any work is done).
pub fn ensure_png(output: &std::path::Path) -> miette::Result<()> {
    let is_png = gridlore::format::Format::of(output).ok() == Some(gridlore::format::Format::Picture);
    if is_png {
        Ok(())
    } else {
        Err(NotPng(output.to_owned()).into())
    }
}

/// Draws `map` at `scale` pixels per cell side, with the legend strip if asked, and writes it.
pub fn write_picture(output: &std::path::Path, map: &AnyMap, scale: u32, with_legend: bool) -> miette::Result<()> {
    ensure_drawable(map.width(), map.height(), scale)?;
    let (img, notes) = match map {
        AnyMap::Categorical(m) => (categorical_image(m, scale), Vec::new()),
        AnyMap::Mass(m) => (mass_image(m, scale), mass_notes(scale)),
    };
    let img = if with_legend { legend::append(&img, &legend::states(), &notes) } else { img };
    picture::write_png(gridlore::format::destination(output), &img)?;
    Ok(())
}
