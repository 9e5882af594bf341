//! `bench reveal -o DIR`: the report, its JSON, and per log the thinned, full,
//! derived and error pictures, each file written atomically.

use super::{LogCase, RevealRun};
use crate::bench::artifacts::{create_dir, json, png, write, ArtifactError};
use crate::eval::reveal::{CellClass, ClassCounts, RevealScore};
use crate::mapping::Thinning;
use crate::render::{self, legend};
use std::path::{Path, PathBuf};

/// The JSON of a whole run (also `--json` on stdout).
#[derive(serde::Serialize)]
pub struct Summary<'a> {
    /// `bench reveal`.
    pub benchmark: &'static str,
    /// The thinning, as on the command line.
    pub thinning: String,
    /// One entry per log.
    pub logs: Vec<LogSummary<'a>>,
}

/// One log's part of [`Summary`].
#[derive(serde::Serialize)]
pub struct LogSummary<'a> {
    /// The log's name.
    pub name: &'a str,
    /// Grid width in cells.
    pub width: u32,
    /// Grid height in cells.
    pub height: u32,
    /// Scans of the whole log.
    pub scans: usize,
    /// Scans the thinned map fused.
    pub kept: usize,
    /// One entry per method.
    pub methods: Vec<MethodSummary<'a>>,
}

/// One method on one log.
#[derive(serde::Serialize)]
pub struct MethodSummary<'a> {
    /// The method.
    pub name: &'a str,
    /// Every revealed cell.
    pub all: ClassFigures,
    /// Lean cells.
    pub lean: ClassFigures,
    /// Vacuous cells.
    pub vacuous: ClassFigures,
    /// Conflicts.
    pub conflict: ClassFigures,
    /// The raw counts, seen and unrevealed cells included.
    pub counts: &'a RevealScore,
}

/// The counts of a class and their ratios (`null` when undefined).
#[derive(serde::Serialize)]
pub struct ClassFigures {
    /// Revealed cells.
    pub revealed: usize,
    /// Decided cells.
    pub decided: usize,
    /// Right cells.
    pub right: usize,
    /// decided / revealed.
    pub decided_share: Option<f64>,
    /// right / decided.
    pub precision: Option<f64>,
    /// right / revealed.
    pub recall: Option<f64>,
}

impl From<&ClassCounts> for ClassFigures {
    fn from(c: &ClassCounts) -> ClassFigures {
        ClassFigures {
            revealed: c.revealed,
            decided: c.decided,
            right: c.right,
            decided_share: c.decided_share(),
            precision: c.precision(),
            recall: c.recall(),
        }
    }
}

/// The JSON summary of `runs`.
pub fn summary<'a>(thinning: &Thinning, cases: &'a [LogCase], runs: &'a [Vec<RevealRun>]) -> Summary<'a> {
    let logs = cases
        .iter()
        .zip(runs)
        .map(|(case, runs)| LogSummary {
            name: &case.name,
            width: case.frame.width,
            height: case.frame.height,
            scans: case.scans,
            kept: case.kept,
            methods: runs
                .iter()
                .map(|r| MethodSummary {
                    name: &r.method,
                    all: (&r.score.all()).into(),
                    lean: r.score.class(CellClass::Lean).into(),
                    vacuous: r.score.class(CellClass::Vacuous).into(),
                    conflict: r.score.class(CellClass::Conflict).into(),
                    counts: &r.score,
                })
                .collect(),
        })
        .collect();
    Summary { benchmark: "reveal", thinning: thinning.label(), logs }
}

/// A method's name as a file name: letters, digits, `-` and `_` kept, the rest `_`.
fn file_stem(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

/// Writes `report.md`, `reveal.json` and the pictures into `dir`; returns the files written.
///
/// # Errors
/// The first file or folder that cannot be written.
pub fn write_all(
    dir: &Path,
    thinning: &Thinning,
    cases: &[LogCase],
    runs: &[Vec<RevealRun>],
    text: &str,
    scale: u32,
) -> Result<Vec<PathBuf>, ArtifactError> {
    create_dir(dir)?;
    let mut written = vec![write(&dir.join("report.md"), text.as_bytes())?];
    written.push(json(&dir.join("reveal.json"), &summary(thinning, cases, runs))?);
    for (case, runs) in cases.iter().zip(runs) {
        let sub = dir.join(file_stem(&case.name));
        create_dir(&sub)?;
        let frame = case.frame.map_frame();
        for (file, masses) in [("thinned.npy", &case.thinned), ("full.npy", &case.full_masses)] {
            let path = sub.join(file);
            crate::format::write_mass(&path, masses, Some(&frame))
                .map_err(|e| ArtifactError { path: path.clone(), source: std::io::Error::other(e.to_string()) })?;
            written.push(path);
        }
        let thinned = render::mass_image(&case.thinned, scale);
        let notes = render::mass_notes(scale);
        let thinned_title = format!("{}: thinned ({}), masses", case.name, thinning.label());
        let mut thinned_notes: Vec<&str> = vec![&thinned_title];
        thinned_notes.extend(notes.iter().copied());
        written.push(png(&sub.join("thinned.png"), &legend::append(&thinned, &legend::states(), &thinned_notes))?);
        let full_title = format!("{}: the whole log, categorized", case.name);
        let full = render::categorical_image(&case.full, scale);
        written.push(png(&sub.join("full.png"), &legend::append(&full, &legend::states(), &[&full_title]))?);
        for r in runs {
            let stem = file_stem(&r.method);
            let title = format!("{}: {} on the thinned map", case.name, r.method);
            let derived = render::categorical_image(&r.derived, scale);
            written.push(png(
                &sub.join(format!("derived-{stem}.png")),
                &legend::append(&derived, &legend::states(), &[&title]),
            )?);
            let errors = render::reveal::error_image(&case.thinned, &r.derived, &case.full, scale);
            let all = r.score.all();
            let line = format!(
                "{}: {}, revealed cells: recall {}, precision {}",
                case.name,
                r.method,
                crate::bench::markdown::percent(all.recall(), 1),
                crate::bench::markdown::percent(all.precision(), 1)
            );
            let img = legend::append(&errors, &render::reveal::error_legend(), &[&line]);
            written.push(png(&sub.join(format!("errors-{stem}.png")), &img)?);
        }
    }
    Ok(written)
}
