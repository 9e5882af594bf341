//! Table 4's map: the Intel Research Lab log mapped at 5 cm with its corrected
//! poses, and a ground truth estimated by aligning the lab's floor plan to it.

use super::table::fractions_sentence;
use super::RealMap;
use crate::mapping::align::{align_plan, AlignOptions, NoWalls};
use crate::mapping::plan::{load_plan, PlanError, PlanStyle};
#[cfg(doc)]
use crate::mapping::read_log;
use crate::mapping::{map_log, FusionOptions, LogGrid, MapLogError, Scan, SensorModel};
use std::path::Path;

/// The log gives no grid, the plan does not read, or it does not align.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum IntelError {
    /// The log gives no grid: e.g. it has no `FLASER` line with a return, or one far pose makes the grid too large.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Grid(#[from] MapLogError),
    /// The floor plan does not read: e.g. `lab_intel.png` is missing or has no white pixel.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Plan(#[from] PlanError),
    /// The plan or the map has no wall to align: e.g. an all-white plan.
    #[error(transparent)]
    #[diagnostic(transparent)]
    NoWalls(#[from] NoWalls),
}

/// Maps the `scans` of the log at `log` the way `gridlore map-log` does with
/// its defaults (`progress` is told how many scans are mapped so far) and
/// aligns the plan at `plan_path` to it. [`read_log`] reads the scans.
///
/// # Errors
/// The plan does not read, the log has no scan, or the map has no wall to align to.
pub fn intel_map(
    log: &Path,
    scans: &[Scan],
    plan_path: &Path,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<RealMap, IntelError> {
    let (mass, _) =
        map_log(log, scans, &LogGrid::default(), &SensorModel::default(), &FusionOptions::default(), progress)?;
    let input = mass.map(|m| m.categorize());
    let plan = load_plan(plan_path, &PlanStyle::default())?;
    let aligned = align_plan(&plan, &input, &AlignOptions::default()).ok_or(NoWalls)?;
    let t = aligned.transform;
    let notes = vec![
        format!(
            "The Intel map ({}×{} cells at 5 cm, {} scans of `{}`) contains {}.",
            input.width(),
            input.height(),
            scans.len(),
            log.display(),
            fractions_sentence(&input.fractions())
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
    Ok(RealMap { input, masses: mass, truth: aligned.truth, notes })
}
