//! Table 3's map: a simulated robot maps a floor plan (default `office_a.png`)
//! and the plan gives the ground truth.

use super::table::fractions_sentence;
use super::RealMap;
use crate::mapping::plan::{load_plan, PlanError, PlanStyle};
use crate::mapping::simulate::{inside_fractions, office_experiment, SimError, SimOptions};
use crate::mapping::{FusionOptions, SensorModel};
use std::path::Path;

/// The plan does not read, or the robot cannot drive it.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum OfficeError {
    /// The plan does not read: e.g. a wrong path to `office_a.png`, or a picture without white pixels.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Plan(#[from] PlanError),
    /// The robot cannot drive the plan: e.g. no free spot is 0.35 m (the default clearance) from every wall.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Simulation(#[from] SimError),
}

/// Simulates the robot in the plan at `plan_path` with sensor and pose noise
/// seeded by `seed`; `progress` is told how many scans are mapped so far.
///
/// # Errors
/// The plan does not read, or the simulation fails.
pub fn office_map(plan_path: &Path, seed: u64, progress: &(dyn Fn(usize) + Sync)) -> Result<RealMap, OfficeError> {
    let plan = load_plan(plan_path, &PlanStyle::default())?;
    let options = SimOptions { seed, ..SimOptions::default() };
    let ex = office_experiment(
        &plan,
        &options,
        options.plan_resolution,
        &SensorModel::default(),
        &FusionOptions::default(),
        progress,
    )?;
    let input = ex.input.map(|m| m.categorize());
    let notes = vec![
        format!(
            "The office map ({}×{} cells at 5 cm, simulated from `{}`, seed {}, {} scans) contains {} (all cells); \
             inside the building (ground truth e/o): {}.",
            input.width(),
            input.height(),
            plan_path.display(),
            seed,
            ex.drive.scans.len(),
            fractions_sentence(&input.fractions()),
            fractions_sentence(&inside_fractions(&input, &ex.truth)),
        ),
        "Paper (Table 3, Evidential FastSLAM, 188×259 cells): 5% occupied, 90% empty, 1% unknown, 4% conflicting."
            .to_owned(),
    ];
    Ok(RealMap { input, masses: ex.input, truth: ex.truth, notes })
}
