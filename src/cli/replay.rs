//! `gridlore replay LOG --every N -o DIR`: a CARMEN log mapped scan by scan as
//! `map-log` maps it, the rules derived again after every N scans by a live
//! session (only what the new scans can reach), each frame's derived map
//! written, and the latency of the updates.

use super::map_log::{read_scans, BagArgs, GridArgs};
use super::mapfile;
use super::memory::MemoryArgs;
use super::outputs::{errln, outln};
use super::program::RulesArgs;
use super::sensor_args::{scan_progress, SensorArgs};
use super::solve::parse_backend;
use gridlore::lower::encode::card::CardEncoding;
use gridlore::mapping::log_map::{check_resolution, log_frame};
use gridlore::mapping::Scan;
use gridlore::session::log_replay::{replay_log, Latency, Replay};
use gridlore::session::{Session, SessionOptions};
use gridlore::solve::sat::Backend;
use miette::IntoDiagnostic;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// The log: CARMEN (`FLASER` lines with corrected poses; `.gz` accepted), or a bag with
    /// LaserScan and TF messages (as `map-log` reads it).
    log: PathBuf,
    #[command(flatten)]
    bag: BagArgs,
    /// Derive again after every N scans (and after the last one).
    #[arg(long, default_value_t = 10, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
    /// The folder of the frames, `frame_NNNNNN.EXT` after NNNNNN scans (created if missing).
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
    /// The frames' map format: a categorical one (`png`, `map`, `yaml`).
    #[arg(long, value_enum, default_value_t = FrameFormat::Png)]
    format: FrameFormat,
    /// Write only the frame after the last scan.
    #[arg(long)]
    last: bool,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    rules: RulesArgs,
    #[command(flatten)]
    grid: GridArgs,
    #[command(flatten)]
    sensor: SensorArgs,
    /// Worker threads (0: one per core). The result does not depend on it.
    #[arg(long, default_value_t = 0, value_name = "N")]
    threads: usize,
    /// Cardinality encoding for count thresholds.
    #[arg(long, value_enum, default_value_t = CardEncoding::SeqCounter)]
    encoding: CardEncoding,
    /// The SAT solver under the MaxSAT loop (same optimum).
    #[arg(long, value_name = "BACKEND", default_value = "cadical", value_parser = parse_backend)]
    sat: Backend,
    #[command(flatten)]
    memory: MemoryArgs,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum FrameFormat {
    Png,
    Map,
    Yaml,
}

impl FrameFormat {
    fn extension(self) -> &'static str {
        match self {
            FrameFormat::Png => "png",
            FrameFormat::Map => "map",
            FrameFormat::Yaml => "yaml",
        }
    }
}

/// The frame written after `scans` scans.
fn frame_path(dir: &Path, scans: usize, format: FrameFormat) -> PathBuf {
    dir.join(format!("frame_{scans:06}.{}", format.extension()))
}

pub fn run(args: Args) -> miette::Result<()> {
    check_resolution(args.grid.resolution)?;
    let (model, fusion) = args.sensor.model()?;
    let program = args.rules.load()?;
    let scans = read_scans(&args.log, &args.bag)?;
    let grid = args.grid.log_grid(&args.memory);
    let frame = log_frame(&args.log, &scans, &grid, &model)?;
    std::fs::create_dir_all(&args.output)
        .into_diagnostic()
        .map_err(|e| e.wrap_err(format!("cannot create the folder `{}`", args.output.display())))?;
    let options = SessionOptions { encoding: args.encoding, backend: args.sat, threads: args.threads };
    let every = usize::try_from(args.every).unwrap_or(usize::MAX);
    let map_frame = frame.map_frame();
    let bar = scan_progress(scans.len(), "replaying");
    let mut write_seconds = 0.0;
    let mut frames = Vec::new();
    let start = Instant::now();
    let total = scans.len();
    let replay: Replay = replay_log(
        &scans,
        &frame,
        &model,
        &fusion,
        program,
        options,
        every,
        &|done| bar.set_position(done as u64),
        |done, session: &Session| -> miette::Result<()> {
            if args.last && done < total {
                return Ok(());
            }
            let t = Instant::now();
            let path = frame_path(&args.output, done, args.format);
            mapfile::write(&path, session.derived(), Some(&map_frame), &[&args.log])?;
            write_seconds += t.elapsed().as_secs_f64();
            frames.push(path);
            Ok(())
        },
    )?;
    let seconds = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let latency = Latency::of(replay.steps.iter().map(|s| s.seconds));
    let log_seconds = log_duration(&scans);
    if args.json {
        let json = serde_json::json!({
            "log": args.log.display().to_string(),
            "scans": scans.len(),
            "every": args.every,
            "width": frame.width,
            "height": frame.height,
            "log_seconds": log_seconds,
            "seconds": seconds,
            "start_seconds": replay.start_seconds,
            "mapping_seconds": replay.mapping_seconds,
            "write_seconds": write_seconds,
            "latency_seconds": latency,
            "frames": frames.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            "updates": replay.steps,
        });
        outln!("{}", serde_json::to_string(&json).into_diagnostic()?)?;
    } else {
        let ms = |s: f64| s * 1000.0;
        outln!(
            "{} scans, {} updates (every {} scans) on {}×{} cells: update latency median {:.1} ms, p95 {:.1} ms, max {:.1} ms",
            scans.len(),
            latency.count,
            args.every,
            frame.width,
            frame.height,
            ms(latency.median),
            ms(latency.p95),
            ms(latency.max)
        )?;
        let log = log_seconds.map_or("no timestamps".to_string(), |s| format!("{s:.1} s"));
        outln!(
            "replay {:.1} s (mapping {:.1} s, start {:.2} s, writing {:.1} s) against the log's {log}",
            seconds,
            replay.mapping_seconds,
            replay.start_seconds,
            write_seconds
        )?;
        errln!("wrote {} frame(s) to `{}`", frames.len(), args.output.display());
    }
    Ok(())
}

/// The time the log covers: its last scan's timestamp minus its first (`None` without timestamps).
fn log_duration(scans: &[Scan]) -> Option<f64> {
    let stamps: Vec<f64> = scans.iter().map(|s| s.timestamp).filter(|t| t.is_finite()).collect();
    let (first, last) = (stamps.first()?, stamps.last()?);
    Some(last - first)
}
