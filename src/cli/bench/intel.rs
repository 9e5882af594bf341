//! `gridlore bench intel`: the paper's Table 4 ([`gridlore::bench::real::intel`]).

use super::real_bench;
use crate::cli::outputs::errln;
use crate::cli::sensor_args::{fractions_line, scan_progress};
use gridlore::bench::data;
use gridlore::bench::real::{intel::intel_map, intel_configs, Bench};
use gridlore::mapping::read_log;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The CARMEN log with corrected poses (default: `data/logs/intel.gfs.log`).
    #[arg(long)]
    log: Option<PathBuf>,
    /// The floor plan giving the estimated ground truth (default: `data/plans/lab_intel.png`).
    #[arg(long)]
    plan: Option<PathBuf>,
    /// Folder for the table, JSON summary, maps and the picture sheet.
    #[arg(short = 'o', long = "output", alias = "out", value_name = "DIR")]
    out: Option<PathBuf>,
    /// Extra rule parameter override for every configuration, `name=value` (repeatable).
    #[arg(long = "set", value_name = "K=V", value_parser = super::parse_override)]
    set: Vec<(String, String)>,
}

pub fn run(args: Args) -> miette::Result<()> {
    let log = data::resolve(args.log, "logs/intel.gfs.log", "laser log", "--log")?;
    let plan_path = data::resolve(args.plan, "plans/lab_intel.png", "floor plan", "--plan")?;
    let scans = read_log(&log)?;
    let bar = scan_progress(scans.len(), "mapping");
    let map = intel_map(&log, &scans, &plan_path, &|done| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    errln!("mapped {}×{} cells: {}", map.input.width(), map.input.height(), fractions_line(&map.input.fractions()));
    let bench = Bench {
        name: "intel",
        input: &map.input,
        truth: &map.truth,
        configs: intel_configs(map.input.width()),
        extra: &args.set,
        notes: map.notes,
        sheet_methods: &["C5", "C1", "BL"],
    };
    real_bench(&bench, args.out.as_deref(), &[&log, &plan_path])
}
