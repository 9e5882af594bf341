//! A real-map experiment on disk: the table, a JSON summary, the maps as
//! pictures and text maps, and the picture sheet of the paper's Fig. 5.

use super::configs::Config;
use super::table;
pub use crate::bench::artifacts::ArtifactError;
use crate::bench::artifacts::{create_dir, json, png, write};
use crate::bench::run::Run;
use crate::eval::Metrics;
use crate::map::CategoricalMap;
use crate::render::sheet;
use std::path::{Path, PathBuf};

/// What one experiment produced, for [`write_all`].
pub struct Experiment<'a> {
    /// "office" or "intel": the sheet's title and the JSON's `benchmark`.
    pub name: &'a str,
    /// The categorical fused map every method derived from.
    pub input: &'a CategoricalMap,
    /// The ground truth the runs are judged against.
    pub truth: &'a CategoricalMap,
    /// The rule configurations; a run whose method has a configuration's name gets it in the JSON.
    pub configs: &'a [Config],
    /// Every run, in table order; each also gives `derived_NAME.map` and `.png`.
    pub runs: &'a [Run],
    /// The printed table with its legend.
    pub table_text: &'a str,
    /// The runs drawn on the sheet between the input and the ground truth, in order.
    pub sheet_methods: &'a [&'a str],
}

#[derive(serde::Serialize)]
struct RunRecord<'a> {
    method: &'a str,
    config: Option<&'a Config>,
    metrics: &'a Metrics,
    seconds: f64,
    memory: &'a crate::bench::memory::MemoryUse,
}

#[derive(serde::Serialize)]
struct Summary<'a> {
    benchmark: &'a str,
    width: u32,
    height: u32,
    input: crate::map::Fractions,
    runs: Vec<RunRecord<'a>>,
}

/// A file-name-safe form of a method name.
fn file_name(method: &str) -> String {
    method.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '-' }).collect()
}

/// Every file [`write_all`] writes into `dir` for runs of these methods, so that
/// a caller can check none of them is an input.
pub fn planned_files<'a>(dir: &Path, methods: impl IntoIterator<Item = &'a str>) -> Vec<PathBuf> {
    let mut stems = vec!["input".to_owned(), "truth".to_owned()];
    stems.extend(methods.into_iter().map(|m| format!("derived_{}", file_name(m))));
    let mut files: Vec<PathBuf> = ["table.md", "summary.json", "sheet.png"].iter().map(|f| dir.join(f)).collect();
    for stem in stems {
        files.push(dir.join(format!("{stem}.map")));
        files.push(dir.join(format!("{stem}.png")));
    }
    files
}

/// Writes everything into `dir` (created if needed); returns the paths written.
///
/// # Errors
/// The first file that cannot be written.
pub fn write_all(dir: &Path, ex: &Experiment) -> Result<Vec<PathBuf>, ArtifactError> {
    create_dir(dir)?;
    let mut written = vec![write(&dir.join("table.md"), ex.table_text.as_bytes())?];
    let summary = Summary {
        benchmark: ex.name,
        width: ex.input.width(),
        height: ex.input.height(),
        input: ex.input.fractions(),
        runs: ex
            .runs
            .iter()
            .map(|r| RunRecord {
                method: &r.method,
                config: ex.configs.iter().find(|c| c.name == r.method),
                metrics: &r.metrics,
                seconds: r.seconds,
                memory: &r.memory,
            })
            .collect(),
    };
    written.push(json(&dir.join("summary.json"), &summary)?);

    let mut maps: Vec<(String, &CategoricalMap)> = vec![("input".into(), ex.input), ("truth".into(), ex.truth)];
    maps.extend(ex.runs.iter().map(|r| (format!("derived_{}", file_name(&r.method)), &r.derived)));
    for (stem, map) in &maps {
        written.push(write(&dir.join(format!("{stem}.map")), crate::format::to_text_map(map).as_bytes())?);
        written.push(png(&dir.join(format!("{stem}.png")), &crate::render::categorical_image(map, 1))?);
    }

    let mut panels: Vec<(String, &CategoricalMap)> = vec![("input".into(), ex.input)];
    for name in ex.sheet_methods {
        if let Some(r) = ex.runs.iter().find(|r| r.method == *name) {
            let label = if r.method == "BL" { "baseline".to_owned() } else { format!("gridlore {}", r.method) };
            panels.push((label, &r.derived));
        }
    }
    panels.push(("ground truth".into(), ex.truth));
    let refs: Vec<(&str, &CategoricalMap)> = panels.iter().map(|(l, m)| (l.as_str(), *m)).collect();
    let title = format!("{}: {}", ex.name, table::fractions_sentence(&ex.input.fractions()));
    written.push(png(&dir.join("sheet.png"), &sheet::sheet(&title, &refs, 1))?);
    Ok(written)
}
