//! `gridlore bench intel`: the paper's Table 4. The Intel Research Lab log is
//! mapped at 5 cm with its corrected poses, the ground truth is estimated by
//! aligning the lab's floor plan to the map, and the baseline and C1..C5 derive
//! the uncertain cells.

use super::{data, real};
use crate::cli::outputs::errln;
use crate::cli::sensor_args::{fractions_line, scan_progress};
use gridlore::experiments::{intel_configs, table};
use gridlore::map::CategoricalMap;
use gridlore::mapping::align::{align_plan, AlignOptions, NoWalls};
use gridlore::mapping::plan::{load_plan, PlanStyle};
use gridlore::mapping::{build_mass_map, read_log, FusionOptions, GridFrame, SensorModel};
use std::path::{Path, PathBuf};

/// Cell size of the paper's Intel map.
const RESOLUTION: f64 = 0.05;

#[derive(clap::Args)]
pub struct Args {
    /// The CARMEN log with corrected poses (default: `data/logs/intel.gfs.log`).
    #[arg(long)]
    log: Option<PathBuf>,
    /// The floor plan giving the estimated ground truth (default: `data/plans/lab_intel.png`).
    #[arg(long)]
    plan: Option<PathBuf>,
    /// Folder for the table, JSON summary, maps and the picture sheet.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Extra rule parameter override for every configuration, `name=value` (repeatable).
    #[arg(long = "set", value_name = "K=V", value_parser = super::parse_override)]
    set: Vec<(String, String)>,
}

#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum IntelError {
    #[error("`{}` holds no FLASER scan with a return", .0.display())]
    #[diagnostic(code(cli::bench::intel::no_scans), help("the log needs `FLASER n r_1..r_n x y theta ...` lines"))]
    NoScans(PathBuf),
    #[error(transparent)]
    #[diagnostic(transparent)]
    NoWalls(#[from] NoWalls),
}

/// Maps the log the way `gridlore map-log` does with its defaults.
fn map_log(path: &Path) -> miette::Result<(CategoricalMap, usize)> {
    let model = SensorModel::default();
    let scans = read_log(path)?;
    // The shipped log: its grid is known to be small, so no bound.
    let frame = GridFrame::around_scans(&scans, RESOLUTION, 0.001, 0.05, u64::MAX, |r| model.is_hit(r))
        .map_err(|e| miette::miette!("the Intel grid is {} × {} cells", e.width, e.height))?
        .ok_or_else(|| IntelError::NoScans(path.to_path_buf()))?;
    let bar = scan_progress(scans.len(), "mapping");
    let mass = build_mass_map(&scans, &frame, &model, &FusionOptions::default(), &|done| bar.set_position(done as u64));
    bar.finish_and_clear();
    Ok((mass.map(|m| m.categorize()), scans.len()))
}

pub fn run(args: Args) -> miette::Result<()> {
    let log = data::resolve(args.log, "logs/intel.gfs.log", "laser log", "--log")?;
    let plan_path = data::resolve(args.plan, "plans/lab_intel.png", "floor plan", "--plan")?;
    let (input, scans) = map_log(&log)?;
    errln!("mapped {}×{} cells: {}", input.width(), input.height(), fractions_line(&input.fractions()));
    let plan = load_plan(&plan_path, &PlanStyle::default())?;
    let aligned = align_plan(&plan, &input, &AlignOptions::default()).ok_or(IntelError::NoWalls(NoWalls))?;
    let t = aligned.transform;
    let notes = vec![
        format!(
            "The Intel map ({}×{} cells at 5 cm, {} scans of `{}`) contains {}.",
            input.width(),
            input.height(),
            scans,
            log.display(),
            table::fractions_sentence(&input.fractions())
        ),
        "Paper (Table 4, Evidential FastSLAM, 569×567 cells): 5% occupied, 57% empty, 28% unknown, 10% conflicting."
            .to_owned(),
        format!(
            "Estimated ground truth: `{}` aligned to the map (scale {:.3} cells/pixel, rotation {:.1}°{}, chamfer {:.2} \
             cells); it agrees with {:.1} % of the map's fixed cells.",
            plan_path.display(),
            t.scale,
            t.rotation.to_degrees().rem_euclid(360.0),
            if t.mirror { ", mirrored" } else { "" },
            aligned.cost,
            100.0 * aligned.agreement
        ),
    ];
    let bench = real::Bench {
        name: "intel",
        input: &input,
        truth: &aligned.truth,
        configs: intel_configs(input.width()),
        extra: &args.set,
        notes,
        sheet_methods: &["C5", "C1", "BL"],
    };
    real::run(bench, args.out.as_deref(), &[&log, &plan_path])
}
