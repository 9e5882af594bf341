//! `gridlore map-log LOG -o MASS.npy`: the evidential map of a CARMEN log with known poses.

use super::mapfile;
use super::memory::MemoryArgs;
use super::outputs::ensure_not_input;
use super::outputs::errln;
use super::sensor_args::{fractions_line, scan_progress, SensorArgs};
use gridlore::format::Format;
use gridlore::mapping::log_map::{check_resolution, log_frame};
use gridlore::mapping::{build_mass_map, read_log, LogGrid, BYTES_PER_CELL};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The log (`FLASER` lines with corrected poses; `.gz` accepted).
    log: PathBuf,
    /// The map to write: `.npy` keeps the masses, `.map`, `.png` and `.yaml` get the categorical map.
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    grid: GridArgs,
    /// Fuse only the first N scans (the grid is still sized from all of them, as `replay` does).
    #[arg(long, value_name = "N")]
    first: Option<usize>,
    #[command(flatten)]
    sensor: SensorArgs,
    #[command(flatten)]
    memory: MemoryArgs,
}

/// How the grid is laid around the scans (`map-log` and `replay`).
#[derive(clap::Args)]
pub struct GridArgs {
    /// Cell size in metres.
    #[arg(long, default_value_t = 0.05)]
    pub resolution: f64,
    /// Fraction of outlying hits left out on each side when sizing the grid.
    #[arg(long, default_value_t = 0.001)]
    pub trim: f64,
    /// Margin (m) around the poses and hits.
    #[arg(long, default_value_t = 0.05)]
    pub margin: f64,
}

impl GridArgs {
    /// The grid these flags ask for, at most as many cells as the memory limit allows.
    pub fn log_grid(&self, memory: &MemoryArgs) -> LogGrid {
        LogGrid {
            resolution: self.resolution,
            trim: self.trim,
            margin: self.margin,
            max_cells: memory.limit() / BYTES_PER_CELL,
        }
    }
}

pub fn run(args: Args) -> miette::Result<()> {
    check_resolution(args.grid.resolution)?;
    let (model, fusion) = args.sensor.model()?;
    ensure_not_input(&args.output, &[&args.log])?;
    Format::of(&args.output)?;
    let scans = read_log(&args.log)?;
    let grid = args.grid.log_grid(&args.memory);
    let fused = &scans[..args.first.unwrap_or(scans.len()).min(scans.len())];
    let bar = scan_progress(fused.len(), "mapping");
    let frame = log_frame(&args.log, &scans, &grid, &model)?;
    let mass = build_mass_map(fused, &frame, &model, &fusion, &|done| bar.set_position(done as u64));
    bar.finish_and_clear();
    mapfile::write_mass(&args.output, &mass, Some(&frame.map_frame()), &[&args.log])?;
    let fractions = mass.map(|m| m.categorize()).fractions();
    errln!(
        "{} scans → {}×{} cells at {} m, origin ({:.3}, {:.3}); {}",
        fused.len(),
        frame.width,
        frame.height,
        frame.resolution,
        frame.origin[0],
        frame.origin[1],
        fractions_line(&fractions)
    );
    Ok(())
}
