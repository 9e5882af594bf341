//! The evidential map of a CARMEN log with known poses: the grid sized around
//! the scans, then every scan fused into it (what `gridlore map-log` and the
//! Intel benchmark do).

use super::carmen::Scan;
use super::frame::{GridFrame, GridTooLarge};
use super::grid_mapping::{build_mass_map, FusionOptions};
use super::sensor::SensorModel;
use crate::map::MassMap;
use std::path::{Path, PathBuf};

/// How the grid is laid around the scans.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogGrid {
    /// Cell size in metres.
    pub resolution: f64,
    /// Fraction of outlying hits left out on each side when sizing the grid.
    pub trim: f64,
    /// Margin in metres around the poses and hits.
    pub margin: f64,
    /// The most cells the grid may have.
    pub max_cells: u64,
}

impl Default for LogGrid {
    /// The paper's 5 cm cells, 0.1 % of the hits trimmed, 5 cm margin, no bound.
    fn default() -> LogGrid {
        LogGrid { resolution: 0.05, trim: 0.001, margin: 0.05, max_cells: u64::MAX }
    }
}

/// The grid of a log cannot be made.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum MapLogError {
    /// `--resolution 0`, `-1`, `nan`.
    #[error("`--resolution` must be a positive number of metres, not {0}")]
    #[diagnostic(code(gridlore::mapping::resolution))]
    Resolution(f64),
    /// A log without one `FLASER` line that has a return.
    #[error("`{}` holds no FLASER scan with a return", .0.display())]
    #[diagnostic(code(gridlore::mapping::no_scans), help("the log needs `FLASER n r_1..r_n x y theta ...` lines"))]
    NoScans(PathBuf),
    /// One pose far from the others (`FLASER 1 1.0 1e300 0 0 ...`) makes the grid too large.
    #[error(
        "`{}` line {line}: the pose ({}, {}) lies far from the other scans; the grid would be {} cells, more than the {} that --max-memory allows",
        path.display(), short(*.x), short(*.y), size(.too_large), .too_large.max_cells
    )]
    #[diagnostic(
        code(gridlore::mapping::far_pose),
        help("correct or remove that line (a pose in metres, like the others), or raise --max-memory")
    )]
    FarPose {
        /// The log file.
        path: PathBuf,
        /// The far scan's line, 1-based.
        line: usize,
        /// The far pose's x, in metres.
        x: f64,
        /// Its y, in metres.
        y: f64,
        /// The size the grid would have, and the bound.
        too_large: GridTooLarge,
    },
    /// The cells are too small for the area the scans cover: `--resolution 1e-300`.
    #[error(
        "at --resolution {} the grid of `{}` would be {} cells, more than the {} that --max-memory allows",
        short(*.resolution), path.display(), size(.too_large), .too_large.max_cells
    )]
    #[diagnostic(code(gridlore::mapping::log_too_large), help("use a coarser --resolution, or raise --max-memory"))]
    TooLarge {
        /// The log file.
        path: PathBuf,
        /// The cell size asked for, in metres (`--resolution`).
        resolution: f64,
        /// The size the grid would have, and the bound.
        too_large: GridTooLarge,
    },
}

/// A number as a person reads it: plain, or in exponent form when tiny or huge.
fn short(v: f64) -> String {
    if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `W × H` of a grid too large to make, in floating point (it may not fit any integer).
fn size(t: &GridTooLarge) -> String {
    format!("{:.3e} × {:.3e}", t.width, t.height)
}

/// Fails on a resolution that is not a positive number (before any log is read).
///
/// # Errors
/// [`MapLogError::Resolution`].
pub fn check_resolution(resolution: f64) -> Result<(), MapLogError> {
    if resolution.is_finite() && resolution > 0.0 {
        Ok(())
    } else {
        Err(MapLogError::Resolution(resolution))
    }
}

/// The grid around the scans of the log at `path` (named in errors).
///
/// # Errors
/// A bad resolution, no scan with a return, or a grid past `grid.max_cells`
/// (naming the far pose's line when one scan alone is the cause).
pub fn log_frame(path: &Path, scans: &[Scan], grid: &LogGrid, model: &SensorModel) -> Result<GridFrame, MapLogError> {
    check_resolution(grid.resolution)?;
    GridFrame::around_scans(scans, grid.resolution, grid.trim, grid.margin, grid.max_cells, |r| model.is_hit(r))
        .map_err(|too_large| match too_large.culprit.map(|i| &scans[i]) {
            Some(scan) => MapLogError::FarPose {
                path: path.to_owned(),
                line: scan.line,
                x: scan.pose.x,
                y: scan.pose.y,
                too_large,
            },
            None => MapLogError::TooLarge { path: path.to_owned(), resolution: grid.resolution, too_large },
        })?
        .ok_or_else(|| MapLogError::NoScans(path.to_owned()))
}

/// The mass map of the scans of the log at `path`, and its grid; `progress` is
/// told how many scans are fused so far.
///
/// # Errors
/// As [`log_frame`].
pub fn map_log(
    path: &Path,
    scans: &[Scan],
    grid: &LogGrid,
    model: &SensorModel,
    fusion: &FusionOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<(MassMap, GridFrame), MapLogError> {
    let frame = log_frame(path, scans, grid, model)?;
    Ok((build_mass_map(scans, &frame, model, fusion, progress), frame))
}
