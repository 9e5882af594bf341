//! `gridlore bench office`: the paper's Table 3. A simulated robot maps a floor
//! plan (default `office_a.png`), the plan gives the ground truth, and the
//! baseline and C1_a..C5_a, C1_b..C5_b derive the uncertain cells.

use super::{data, real};
use crate::cli::outputs::errln;
use crate::cli::sensor_args::{fractions_line, scan_progress};
use gridlore::experiments::{office_configs, table};
use gridlore::map::{Fractions, State};
use gridlore::mapping::plan::{load_plan, PlanStyle};
use gridlore::mapping::simulate::{office_experiment, SimOptions};
use gridlore::mapping::{FusionOptions, SensorModel};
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
    #[arg(long)]
    out: Option<PathBuf>,
    /// Extra rule parameter override for every configuration, `name=value` (repeatable).
    #[arg(long = "set", value_name = "K=V", value_parser = super::parse_override)]
    set: Vec<(String, String)>,
}

/// The fractions of the cells whose ground truth is e or o (inside the building).
fn inside_fractions(input: &gridlore::map::CategoricalMap, truth: &gridlore::map::CategoricalMap) -> Fractions {
    let inside: Vec<State> =
        input.cells().iter().zip(truth.cells()).filter(|(_, t)| t.is_fixed()).map(|(i, _)| *i).collect();
    let share = |s: State| inside.iter().filter(|&&c| c == s).count() as f64 / inside.len().max(1) as f64;
    Fractions {
        empty: share(State::Empty),
        occupied: share(State::Occupied),
        unknown: share(State::Unknown),
        conflict: share(State::Conflict),
    }
}

pub fn run(args: Args) -> miette::Result<()> {
    let plan_path = data::resolve(args.plan, "plans/office_a.png", "floor plan", "--plan")?;
    let plan = load_plan(&plan_path, &PlanStyle::default())?;
    let options = SimOptions { seed: args.seed, ..SimOptions::default() };
    let bar = scan_progress(0, "simulating and mapping");
    let ex = office_experiment(
        &plan,
        &options,
        options.plan_resolution,
        &SensorModel::default(),
        &FusionOptions::default(),
        &|done| bar.set_position(done as u64),
    )?;
    bar.finish_and_clear();
    let input = ex.input.map(|m| m.categorize());
    let width = input.width();
    let notes = vec![
        format!(
            "The office map ({}×{} cells at 5 cm, simulated from `{}`, seed {}, {} scans) contains {} (all cells); \
             inside the building (ground truth e/o): {}.",
            width,
            input.height(),
            plan_path.display(),
            args.seed,
            ex.drive.scans.len(),
            table::fractions_sentence(&input.fractions()),
            table::fractions_sentence(&inside_fractions(&input, &ex.truth)),
        ),
        "Paper (Table 3, Evidential FastSLAM, 188×259 cells): 5% occupied, 90% empty, 1% unknown, 4% conflicting."
            .to_owned(),
    ];
    errln!("mapped {}×{} cells: {}", width, input.height(), fractions_line(&input.fractions()));
    let bench = real::Bench {
        name: "office",
        input: &input,
        truth: &ex.truth,
        configs: office_configs(width),
        extra: &args.set,
        notes,
        sheet_methods: &["C5_a", "C1_a", "BL"],
    };
    real::run(bench, args.out.as_deref(), &[&plan_path])
}
