//! `gridlore map-log LOG -o MASS.npy`: the evidential map of a CARMEN log with known poses.

use super::mapfile;
use super::memory::MemoryArgs;
use super::outputs::ensure_not_input;
use super::outputs::errln;
use super::sensor_args::{fractions_line, scan_progress, SensorArgs};
use gridlore::format::Format;
use gridlore::mapping::log_map::check_resolution;
use gridlore::mapping::{map_log, read_log, LogGrid, BYTES_PER_CELL};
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

pub fn run(args: Args) -> miette::Result<()> {
    check_resolution(args.resolution)?;
    let (model, fusion) = args.sensor.model()?;
    ensure_not_input(&args.output, &[&args.log])?;
    Format::of(&args.output)?;
    let scans = read_log(&args.log)?;
    let grid = LogGrid {
        resolution: args.resolution,
        trim: args.trim,
        margin: args.margin,
        max_cells: args.memory.limit() / BYTES_PER_CELL,
    };
    let bar = scan_progress(scans.len(), "mapping");
    let (mass, frame) = map_log(&args.log, &scans, &grid, &model, &fusion, &|done| bar.set_position(done as u64))?;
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
