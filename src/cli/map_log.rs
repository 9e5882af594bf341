//! `gridlore map-log LOG -o MASS.npy`: the evidential map of a CARMEN log with known poses,
//! or of a bag's LaserScan messages with their poses from TF.

use super::mapfile;
use super::memory::MemoryArgs;
use super::outputs::ensure_not_input;
use super::outputs::errln;
use super::sensor_args::{fractions_line, scan_progress, SensorArgs};
use gridlore::format::bag;
use gridlore::format::Format;
use gridlore::mapping::bag_scans::{read_bag_scans, ScanTopics};
use gridlore::mapping::log_map::{check_resolution, log_frame};
use gridlore::mapping::{build_mass_map, read_log, LogGrid, Scan, BYTES_PER_CELL};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The log: CARMEN (`FLASER` lines with corrected poses; `.gz` accepted), or a bag (ROS 2
    /// `.mcap`, `.db3` or bag folder, ROS 1 `.bag`) with LaserScan and TF messages.
    log: PathBuf,
    #[command(flatten)]
    bag: BagArgs,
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

/// Where a bag's scans and their poses are (`map-log` and `replay`).
#[derive(clap::Args)]
pub struct BagArgs {
    /// In a bag: the `sensor_msgs/LaserScan` topic.
    #[arg(long, default_value = "/scan", value_name = "TOPIC")]
    pub scan: String,
    /// In a bag: the `tf2_msgs/TFMessage` topic of the stamped transforms.
    #[arg(long, default_value = "/tf", value_name = "TOPIC")]
    pub tf: String,
    /// In a bag: the topic of the static transforms.
    #[arg(long, default_value = "/tf_static", value_name = "TOPIC")]
    pub tf_static: String,
    /// In a bag: the frame the map is made in; each scan's laser pose is looked up in it at the scan's stamp.
    #[arg(long, default_value = "map", value_name = "FRAME")]
    pub frame: String,
}

impl Default for BagArgs {
    /// The flags' defaults, for the commands that read bags without the flags (`fit --reveal`).
    fn default() -> BagArgs {
        BagArgs { scan: "/scan".into(), tf: "/tf".into(), tf_static: "/tf_static".into(), frame: "map".into() }
    }
}

/// A scan skipped for want of a pose, and the bag's scans all skipped.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("`{}`: none of the {messages} scans on `{topic}` has a pose in frame `{frame}`; scan {first}: {reason}", path.display())]
#[diagnostic(
    code(gridlore::cli::no_scan_pose),
    help("name the map frame with --frame and the TF topics with --tf and --tf-static")
)]
pub struct NoScanPose {
    path: PathBuf,
    topic: String,
    frame: String,
    messages: usize,
    first: usize,
    reason: String,
}

/// The scans of a CARMEN log or of a bag (telling how many scans of a bag had no pose).
pub fn read_scans(log: &Path, args: &BagArgs) -> miette::Result<Vec<Scan>> {
    if !bag::is_bag(log) {
        return Ok(read_log(log)?);
    }
    let topics = ScanTopics {
        scan: args.scan.clone(),
        tf: args.tf.clone(),
        tf_static: args.tf_static.clone(),
        frame: args.frame.clone(),
    };
    let read = read_bag_scans(log, &topics)?;
    if let Some((first, reason)) = &read.first_skip {
        if read.scans.is_empty() {
            return Err(NoScanPose {
                path: log.to_path_buf(),
                topic: topics.scan,
                frame: topics.frame,
                messages: read.messages,
                first: *first,
                reason: reason.clone(),
            }
            .into());
        }
        errln!(
            "warning: {} of {} scans skipped without a pose in `{}` (scan {first}: {reason})",
            read.skipped,
            read.messages,
            topics.frame
        );
    }
    if read.bad_transforms > 0 {
        errln!(
            "warning: {} transforms with a zero or non-finite rotation or translation left out",
            read.bad_transforms
        );
    }
    Ok(read.scans)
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
    let scans = read_scans(&args.log, &args.bag)?;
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
