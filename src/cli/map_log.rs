//! `gridlore map-log LOG -o MASS.npy`: the evidential map of a CARMEN log with known poses.

use super::mapfile;
use super::memory::MemoryArgs;
use super::outputs::ensure_not_input;
use super::outputs::errln;
use super::sensor_args::{fractions_line, scan_progress, SensorArgs};
use gridlore::format::Format;
use gridlore::mapping::{build_mass_map, read_log, GridFrame, GridTooLarge, BYTES_PER_CELL};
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
    #[command(flatten)]
    memory: MemoryArgs,
}

#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum MapLogError {
    #[error("`--resolution` must be a positive number of metres, not {0}")]
    #[diagnostic(code(cli::map_log::resolution))]
    Resolution(f64),
    #[error("`{}` holds no FLASER scan with a return", .0.display())]
    #[diagnostic(code(cli::map_log::no_scans), help("the log needs `FLASER n r_1..r_n x y theta ...` lines"))]
    NoScans(PathBuf),
    #[error(
        "`{}` line {line}: the pose ({}, {}) lies far from the other scans; the grid would be {} cells, more than the {} that --max-memory allows",
        path.display(), short(*.x), short(*.y), size(.too_large), .too_large.max_cells
    )]
    #[diagnostic(
        code(cli::map_log::far_pose),
        help("correct or remove that line (a pose in metres, like the others), or raise --max-memory")
    )]
    FarPose { path: PathBuf, line: usize, x: f64, y: f64, too_large: GridTooLarge },
    #[error(
        "at --resolution {} the grid of `{}` would be {} cells, more than the {} that --max-memory allows",
        short(*.resolution), path.display(), size(.too_large), .too_large.max_cells
    )]
    #[diagnostic(code(cli::map_log::too_large), help("use a coarser --resolution, or raise --max-memory"))]
    TooLarge { path: PathBuf, resolution: f64, too_large: GridTooLarge },
}

/// A number as a person reads it: plain, or in exponent form when tiny or huge.
fn short(v: f64) -> String {
    if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `W × H` of a grid too large to make, in floating point (it may not fit any integer).
fn size(t: &GridTooLarge) -> String {
    format!("{:.3e} × {:.3e}", t.width, t.height)
}

pub fn run(args: Args) -> miette::Result<()> {
    if !(args.resolution.is_finite() && args.resolution > 0.0) {
        return Err(MapLogError::Resolution(args.resolution).into());
    }
    let (model, fusion) = args.sensor.model()?;
    ensure_not_input(&args.output, &[&args.log])?;
    Format::of(&args.output)?;
    let scans = read_log(&args.log)?;
    let max_cells = args.memory.limit() / BYTES_PER_CELL;
    let frame =
        GridFrame::around_scans(&scans, args.resolution, args.trim, args.margin, max_cells, |r| model.is_hit(r))
            .map_err(|too_large| match too_large.culprit.map(|i| &scans[i]) {
                Some(scan) => MapLogError::FarPose {
                    path: args.log.clone(),
                    line: scan.line,
                    x: scan.pose.x,
                    y: scan.pose.y,
                    too_large,
                },
                None => MapLogError::TooLarge { path: args.log.clone(), resolution: args.resolution, too_large },
            })?
            .ok_or_else(|| MapLogError::NoScans(args.log.clone()))?;
    let bar = scan_progress(scans.len(), "mapping");
    let mass = build_mass_map(&scans, &frame, &model, &fusion, &|done| bar.set_position(done as u64));
    bar.finish_and_clear();
    mapfile::write_mass(&args.output, &mass, Some(&frame.map_frame()), &[&args.log])?;
    let fractions = mass.map(|m| m.categorize()).fractions();
    errln!(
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
