//! `gridlore map-log LOG -o MASS.npy`: the evidential map of a CARMEN log with known poses.

use super::mapfile;
use super::outputs::ensure_not_input;
use super::sensor_args::{fractions_line, scan_progress, SensorArgs};
use gridlore::format::Format;
use gridlore::mapping::{build_mass_map, read_log, GridFrame};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The log (`FLASER` lines with corrected poses; `.gz` accepted).
    log: PathBuf,
    /// The map to write: `.npy` keeps the masses, `.map`, `.png` and `.yaml` get the categorical map.
    #[arg(short, long)]
    output: PathBuf,
    /// Cell size in metres.
    #[arg(long, default_value_t = 0.05)]
    resolution: f64,
    /// Fraction of outlying hits left out on each side when sizing the grid.
    #[arg(long, default_value_t = 0.001)]
    trim: f64,
    /// Margin (m) around the poses and hits.
    #[arg(long, default_value_t = 0.05)]
    margin: f64,
    #[command(flatten)]
    sensor: SensorArgs,
}

#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum MapLogError {
    #[error("`--resolution` must be a positive number of metres, not {0}")]
    #[diagnostic(code(cli::map_log::resolution))]
    Resolution(f64),
    #[error("`{}` holds no FLASER scan with a return", .0.display())]
    #[diagnostic(code(cli::map_log::no_scans), help("the log needs `FLASER n r_1..r_n x y theta ...` lines"))]
    NoScans(PathBuf),
}

pub fn run(args: Args) -> miette::Result<()> {
    if !(args.resolution.is_finite() && args.resolution > 0.0) {
        return Err(MapLogError::Resolution(args.resolution).into());
    }
    let (model, fusion) = args.sensor.model()?;
    ensure_not_input(&args.output, &[&args.log])?;
    Format::of(&args.output)?;
    let scans = read_log(&args.log)?;
    let frame = GridFrame::around_scans(&scans, args.resolution, args.trim, args.margin, |r| model.is_hit(r))
        .ok_or_else(|| MapLogError::NoScans(args.log.clone()))?;
    let bar = scan_progress(scans.len(), "mapping");
    let mass = build_mass_map(&scans, &frame, &model, &fusion, &|done| bar.set_position(done as u64));
    bar.finish_and_clear();
    mapfile::write_mass(&args.output, &mass, Some(&frame.map_frame()), &[&args.log])?;
    let fractions = mass.map(|m| m.categorize()).fractions();
    eprintln!(
        "{} scans → {}×{} cells at {} m, origin ({:.3}, {:.3}); {}",
        scans.len(),
        frame.width,
        frame.height,
        frame.resolution,
        frame.origin[0],
        frame.origin[1],
        fractions_line(&fractions)
    );
    Ok(())
}
