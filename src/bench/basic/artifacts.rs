//! Writing a benchmark's results into an output folder: the table, JSON of
//! every run and of the summary, the maps, picture sheets and the plot.

use super::{CaseResult, Row};
use crate::bench::artifacts::{create_dir, json, png, write, ArtifactError};
use crate::render::plot::{self, Series};
use crate::render::sheet;
use std::io;
use std::path::{Path, PathBuf};

/// Largest side of a sheet panel in pixels; small maps get bigger cells.
const PANEL_PIXELS: u32 = 180;

/// The file-name stem of a case: `door_15_r0`.
fn stem(r: &CaseResult) -> String {
    format!("{}_{:.0}_r{}", r.case.structure, r.case.level * 100.0, r.case.repetition)
}

#[derive(serde::Serialize)]
struct RunRecord<'a> {
    structure: &'a str,
    level: f64,
    repetition: u32,
    seed: u64,
    method: &'a str,
    metrics: &'a crate::eval::Metrics,
    seconds: f64,
    memory: &'a crate::bench::memory::MemoryUse,
}

/// The plot's lines: ACC and CorD of every method at each level, the mean over
/// seeds (repetitions) of the mean over structures, with the lowest and highest
/// of those per-seed means as the spread.
pub fn plot_series(results: &[CaseResult]) -> Vec<Series> {
    let mut methods: Vec<&str> = Vec::new();
    let mut levels: Vec<f64> = Vec::new();
    let mut repetitions: Vec<u32> = Vec::new();
    for r in results {
        for run in &r.runs {
            if !methods.contains(&run.method.as_str()) {
                methods.push(&run.method);
            }
        }
        if !levels.contains(&r.case.level) {
            levels.push(r.case.level);
        }
        if !repetitions.contains(&r.case.repetition) {
            repetitions.push(r.case.repetition);
        }
    }
    type Criterion = fn(&crate::eval::Metrics) -> Option<f64>;
    let criteria: [(&str, Criterion); 2] = [("ACC", |m| m.acc), ("CorD", |m| m.cor_d)];
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let mut out = Vec::new();
    for (name, get) in criteria {
        for m in &methods {
            let (mut points, mut spread) = (Vec::new(), Vec::new());
            for &l in &levels {
                // One value per seed: the mean over the structures where the criterion is defined.
                let per_seed: Vec<f64> = repetitions
                    .iter()
                    .filter_map(|&rep| {
                        let vals: Vec<f64> = results
                            .iter()
                            .filter(|r| r.case.level == l && r.case.repetition == rep)
                            .flat_map(|r| r.runs.iter().filter(|run| run.method == *m))
                            .filter_map(|run| get(&run.metrics))
                            .collect();
                        mean(&vals)
                    })
                    .collect();
                if let Some(v) = mean(&per_seed) {
                    points.push((l, v));
                    let (lo, hi) =
                        per_seed.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
                    spread.push((lo, hi));
                }
            }
            out.push(Series { method: (*m).to_owned(), criterion: name.to_owned(), points, spread });
        }
    }
    out
}

/// Writes everything into `dir` (created if needed) and returns the paths
/// written, in order.
///
/// # Errors
/// The first file that cannot be written. Sheets are drawn for the first repetition of each
/// (structure, level); maps are written for every case.
pub fn write_all(
    dir: &Path,
    results: &[CaseResult],
    rows: &[Row],
    table_text: &str,
) -> Result<Vec<PathBuf>, ArtifactError> {
    let maps_dir = dir.join("maps");
    let sheets_dir = dir.join("sheets");
    create_dir(&maps_dir)?;
    create_dir(&sheets_dir)?;
    let mut written = vec![write(&dir.join("table.md"), table_text.as_bytes())?];

    let records: Vec<RunRecord> = results
        .iter()
        .flat_map(|r| {
            r.runs.iter().map(move |run| RunRecord {
                structure: &r.case.structure,
                level: r.case.level,
                repetition: r.case.repetition,
                seed: r.case.seed,
                method: &run.method,
                metrics: &run.metrics,
                seconds: run.seconds,
                memory: &run.memory,
            })
        })
        .collect();
    // Through `serde_json::Value`, whose objects keep their keys sorted: the
    // layout these files have always had.
    for (name, value) in [("runs.json", serde_json::to_value(&records)), ("summary.json", serde_json::to_value(rows))] {
        let path = dir.join(name);
        let value = value.map_err(|e| ArtifactError { path: path.clone(), source: io::Error::other(e) })?;
        written.push(json(&path, &value)?);
    }

    for r in results {
        let stem = stem(r);
        let mut maps = vec![("input", &r.case.input), ("truth", &r.case.truth)];
        maps.extend(r.runs.iter().map(|run| (run.method.as_str(), &run.derived)));
        for (what, map) in maps {
            let path = maps_dir.join(format!("{stem}_{what}.map"));
            written.push(write(&path, crate::format::to_text_map(map).as_bytes())?);
        }
        if r.case.repetition == 0 {
            // The paper's Fig. 5 order: input | the rules | the baseline | ground truth.
            let mut panels = vec![("input", &r.case.input)];
            let (baselines, others): (Vec<_>, Vec<_>) = r.runs.iter().partition(|run| run.method == "BL");
            panels.extend(others.iter().chain(&baselines).map(|run| (run.method.as_str(), &run.derived)));
            panels.push(("ground truth", &r.case.truth));
            let side = r.case.truth.width().max(r.case.truth.height()).max(1);
            let scale = (PANEL_PIXELS / side).max(1);
            let title = format!("{} {:.0}% repetition {}", r.case.structure, r.case.level * 100.0, r.case.repetition);
            written.push(png(&sheets_dir.join(format!("{stem}.png")), &sheet::sheet(&title, &panels, scale))?);
        }
    }

    let notes = [
        "BL: the paper's baseline filter; BK: gridlore with the paper's rules (background knowledge).",
        "Points: the mean over seeds of the mean over structures; bars: the lowest and highest seed.",
    ];
    let title = "ACC and CorD against uncertainty (mean over structures and seeds)";
    let series = plot_series(results);
    let (svg_path, png_path) = (dir.join("acc_cord.svg"), dir.join("acc_cord.png"));
    let failed = |path: &Path, e: plot::PlotError| ArtifactError { path: path.to_owned(), source: io::Error::other(e) };
    let svg = plot::svg(title, &series, &notes).map_err(|e| failed(&svg_path, e))?;
    written.push(write(&svg_path, svg.as_bytes())?);
    let picture = plot::png(title, &series, &notes).map_err(|e| failed(&png_path, e))?;
    written.push(png(&png_path, &picture)?);
    Ok(written)
}
