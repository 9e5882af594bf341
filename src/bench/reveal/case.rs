//! A log mapped twice on one grid: whole, and thinned.

use crate::fit::Example;
use crate::map::evidence::Evidence;
use crate::map::{CategoricalMap, MassMap};
use crate::mapping::log_map::{log_frame, MapLogError};
use crate::mapping::{build_mass_map, FusionOptions, GridFrame, LogGrid, Scan, SensorModel, Thinning};
use std::path::Path;
use std::sync::Arc;

/// One log, whole and thinned, in the whole log's grid.
#[derive(Clone, Debug)]
pub struct LogCase {
    /// Its name in tables and file names (the log's file name without `.log`/`.gz`).
    pub name: String,
    /// The grid of the whole log; the thinned map lies in the same cells.
    pub frame: GridFrame,
    /// The scans of the whole log.
    pub scans: usize,
    /// The scans the thinned map fused (for `--beams`, all of them, each with fewer beams).
    pub kept: usize,
    /// The masses of the thinned log: what the methods derive from.
    pub thinned: MassMap,
    /// The masses of the whole log.
    pub full_masses: MassMap,
    /// The map of the whole log, categorized: the truth where it is e or o.
    pub full: CategoricalMap,
}

/// The log's name: its file name without `.gz`, `.log` and `.gfs`.
pub fn log_name(path: &Path) -> String {
    let mut name = path.file_name().map_or_else(|| "log".to_owned(), |n| n.to_string_lossy().into_owned());
    for ext in [".gz", ".log", ".gfs", "-corrected"] {
        if let Some(stem) = name.strip_suffix(ext) {
            name = stem.to_owned();
        }
    }
    name
}

/// Maps `scans` (read from `path`) whole and thinned by `thinning` on the grid
/// of the whole log; `progress` is told the scans fused so far (both maps).
///
/// # Errors
/// The grid of the log cannot be made ([`log_frame`]).
pub fn map_case(
    path: &Path,
    scans: &[Scan],
    thinning: &Thinning,
    grid: &LogGrid,
    model: &SensorModel,
    fusion: &FusionOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<LogCase, MapLogError> {
    let frame = log_frame(path, scans, grid, model)?;
    let full_masses = build_mass_map(scans, &frame, model, fusion, progress);
    let full = full_masses.map(|m| m.categorize());
    let kept_scans = thinning.apply(scans);
    let thinned = build_mass_map(&kept_scans, &frame, model, fusion, &|n| progress(scans.len() + n));
    Ok(LogCase { name: log_name(path), frame, scans: scans.len(), kept: kept_scans.len(), thinned, full_masses, full })
}

impl LogCase {
    /// The log as a fitting example (SEMANTICS §9.4): the thinned map, its masses kept for
    /// the rules, with the full map as truth, so the evaluated cells are the revealed ones.
    pub fn example(&self) -> Example {
        Example {
            name: self.name.clone(),
            input: self.thinned.map(|m| m.categorize()),
            evidence: Some(Arc::new(Evidence::of_masses(&self.thinned))),
            truth: self.full.clone(),
        }
    }
}

/// The precision of the larger-mass filter on the revealed cells of `cases`, pooled;
/// `None` when it decides none.
pub fn larger_mass_precision(cases: &[LogCase]) -> Option<f64> {
    let (mut right, mut decided) = (0, 0);
    for case in cases {
        let derived = crate::eval::larger_mass::larger_mass(&case.thinned);
        if let Ok(s) = crate::eval::reveal::score(&case.thinned, &derived, &case.full) {
            right += s.all().right;
            decided += s.all().decided;
        }
    }
    (decided > 0).then(|| right as f64 / decided as f64)
}
