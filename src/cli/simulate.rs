//! `gridlore simulate --plan PLAN.png -o DIR`: the office experiment with known ground truth.

use super::memory::MemoryArgs;
use super::outputs::errln;
use super::outputs::{ensure_not_input, print_warnings};
use super::sensor_args::{fractions_line, scan_progress, SensorArgs};
use gridlore::format::output::write_atomically;
use gridlore::format::{self, picture};
use gridlore::mapping::plan::{load_plan, PlanStyle};
use gridlore::mapping::simulate::{experiment_frame, inside_fractions, office_experiment, SimOptions};
use gridlore::mapping::{carmen, BYTES_PER_CELL};
use gridlore::render::{categorical_image, mass_image};
use miette::{IntoDiagnostic, WrapErr};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The floor plan (white free, dark walls, light grey outside).
    #[arg(long)]
    plan: PathBuf,
    /// The folder to write input.npy, input.map, truth.map and their pictures into.
    #[arg(short, long)]
    output: PathBuf,
    /// Also write the scans as a CARMEN log, `scans.log` (FLASER lines with the
    /// estimated poses, TRUEPOS lines with the true ones), for `map-log` or other mappers.
    #[arg(long)]
    log: bool,
    /// Cell size (m) of the maps.
    #[arg(long, default_value_t = 0.05)]
    resolution: f64,
    /// Metres per plan pixel.
    #[arg(long, default_value_t = 0.05)]
    plan_resolution: f64,
    /// Seed of the simulated noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Standard deviation (m) of the range noise.
    #[arg(long, default_value_t = SimOptions::default().range_noise)]
    range_noise: f64,
    /// Standard deviation (m) of the pose estimate's position error.
    #[arg(long, default_value_t = SimOptions::default().position_noise)]
    position_noise: f64,
    /// Standard deviation (degrees) of the pose estimate's heading error.
    #[arg(long, default_value_t = SimOptions::default().heading_noise.to_degrees())]
    heading_noise: f64,
    /// Distance (m) the robot keeps from walls.
    #[arg(long, default_value_t = SimOptions::default().clearance)]
    clearance: f64,
    /// Spacing (m) of the tour's waypoints.
    #[arg(long, default_value_t = SimOptions::default().waypoint_spacing)]
    waypoint_spacing: f64,
    /// Distance (m) driven between scans.
    #[arg(long, default_value_t = SimOptions::default().scan_spacing)]
    scan_spacing: f64,
    #[command(flatten)]
    sensor: SensorArgs,
    #[command(flatten)]
    memory: MemoryArgs,
}

#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("cannot create the output folder `{}`", path.display())]
#[diagnostic(code(gridlore::cli::simulate_folder))]
struct Folder {
    path: PathBuf,
    #[source]
    source: std::io::Error,
}

pub fn run(args: Args) -> miette::Result<()> {
    let (model, fusion) = args.sensor.model()?;
    let options = SimOptions {
        seed: args.seed,
        plan_resolution: args.plan_resolution,
        range_noise: args.range_noise,
        position_noise: args.position_noise,
        heading_noise: args.heading_noise.to_radians(),
        clearance: args.clearance,
        waypoint_spacing: args.waypoint_spacing,
        scan_spacing: args.scan_spacing,
        max_cells: args.memory.limit() / BYTES_PER_CELL,
        ..SimOptions::default()
    };
    let plan = load_plan(&args.plan, &PlanStyle::default())?;
    experiment_frame(&plan, &options, args.resolution)?;
    std::fs::create_dir_all(&args.output).map_err(|source| Folder { path: args.output.clone(), source })?;
    let files = ["input.npy", "input.map", "truth.map", "input.png", "input_mass.png", "truth.png"]
        .map(|name| args.output.join(name));
    let log_path = args.log.then(|| args.output.join("scans.log"));
    for file in files.iter().chain(&log_path) {
        ensure_not_input(file, &[&args.plan])?;
    }
    let bar = scan_progress(0, "mapping");
    let ex =
        office_experiment(&plan, &options, args.resolution, &model, &fusion, &|done| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    let input = ex.input.map(|m| m.categorize());
    let frame = ex.frame.map_frame();
    format::write_mass(&files[0], &ex.input, Some(&frame))?;
    print_warnings(&format::write_categorical(&files[1], &input, Some(&frame))?);
    print_warnings(&format::write_categorical(&files[2], &ex.truth, Some(&frame))?);
    picture::write_png(&files[3], &categorical_image(&input, 1))?;
    picture::write_png(&files[4], &mass_image(&ex.input, 1))?;
    picture::write_png(&files[5], &categorical_image(&ex.truth, 1))?;
    if let Some(path) = &log_path {
        let source = format!("gridlore simulate --plan {} --seed {}", args.plan.display(), args.seed);
        write_atomically(path, |w| carmen::write_log(w, &ex.drive.scans, &ex.drive.true_poses, &source))
            .into_diagnostic()
            .wrap_err_with(|| format!("cannot write `{}`", path.display()))?;
    }
    errln!(
        "{} scans → {}×{} cells; all cells: {}; inside the building: {}",
        ex.drive.scans.len(),
        input.width(),
        input.height(),
        fractions_line(&input.fractions()),
        fractions_line(&inside_fractions(&input, &ex.truth))
    );
    Ok(())
}
