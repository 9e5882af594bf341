//! `gridlore bench office`: the paper's Table 3 ([`gridlore::bench::real::office`]).

use super::real_bench;
use crate::cli::outputs::errln;
use crate::cli::sensor_args::{fractions_line, scan_progress};
use gridlore::bench::data;
use gridlore::bench::real::{office::office_map, office_configs, Bench};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The floor plan, 5 cm per pixel (default: `data/plans/office_a.png`).
    #[arg(long)]
    plan: Option<PathBuf>,
    /// Seed of the simulated sensor and pose noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Folder for the table, JSON summary, maps and the picture sheet.
    #[arg(short = 'o', long = "output", alias = "out", value_name = "DIR")]
    out: Option<PathBuf>,
    /// Extra rule parameter override for every configuration, `name=value` (repeatable).
    #[arg(long = "set", value_name = "K=V", value_parser = super::parse_override)]
    set: Vec<(String, String)>,
}

pub fn run(args: Args) -> miette::Result<()> {
    let plan_path = data::resolve(args.plan, "plans/office_a.png", "floor plan", "--plan")?;
    let bar = scan_progress(0, "simulating and mapping");
    let map = office_map(&plan_path, args.seed, &|done| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    errln!("mapped {}×{} cells: {}", map.input.width(), map.input.height(), fractions_line(&map.input.fractions()));
    let bench = Bench {
        name: "office",
        input: &map.input,
        truth: &map.truth,
        configs: office_configs(map.input.width()),
        extra: &args.set,
        notes: map.notes,
        sheet_methods: &["C5_a", "C1_a", "BL"],
    };
    real_bench(&bench, args.out.as_deref(), &[&plan_path])
}
