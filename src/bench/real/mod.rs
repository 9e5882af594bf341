//! The paper's real-map experiments (Section 6.3, Tables 3 and 4): one fused
//! map with its ground truth, the baseline and a list of rule configurations,
//! each derivation in its own child process.
//!
//! | concern | module |
//! |---|---|
//! | configurations C1..C5 (wall length as a share of the width, weights) | [`configs`] |
//! | the simulated office map and its plan's ground truth (Table 3) | [`office`] |
//! | the Intel map and the aligned floor plan (Table 4) | [`intel`] |
//! | the table in the layout of Tables 3 and 4 | [`table`] |
//! | table, JSON, pictures and the sheet on disk | [`artifacts`] |

pub mod artifacts;
pub mod configs;
pub mod intel;
pub mod office;
pub mod table;

pub use configs::{intel_configs, office_configs, wall_len_for, Config, Weights};

use super::isolated::Isolated;
use super::method::{Method, Methods};
use super::run::{run_methods, At, Run, RunError};
use crate::check::LoadFailure;
use crate::map::CategoricalMap;
use std::path::{Path, PathBuf};

/// A real map with its ground truth and the lines printed under its table:
/// what [`office::office_map`] and [`intel::intel_map`] make.
pub struct RealMap {
    /// The fused map, categorized: the methods' input.
    pub input: CategoricalMap,
    /// The fused masses `input` was categorized from (what `mass(...)` tests read).
    pub masses: crate::map::MassMap,
    /// The ground truth in the same cells: walls o, free e, outside Θ.
    pub truth: CategoricalMap,
    /// Lines printed under the table: the map's provenance, size and fractions, and the paper's.
    pub notes: Vec<String>,
}

/// One real-map benchmark, ready to run.
pub struct Bench<'a> {
    /// "office" or "intel": the sheet's title and the JSON's `benchmark`.
    pub name: &'a str,
    /// The categorical fused map every method derives from.
    pub input: &'a CategoricalMap,
    /// Its ground truth, of the same size.
    pub truth: &'a CategoricalMap,
    /// The rule configurations, in table order (after the baseline `BL`).
    pub configs: Vec<Config>,
    /// Extra `--set` overrides, applied after each configuration's own.
    pub extra: &'a [(String, String)],
    /// Lines printed under the table (input fractions, provenance).
    pub notes: Vec<String>,
    /// The runs drawn on the sheet between the input and the ground truth, in order.
    pub sheet_methods: &'a [&'a str],
}

/// `--out` would overwrite a file the benchmark read.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("refusing to overwrite the input `{}`", path.display())]
#[diagnostic(code(gridlore::bench::overwrite), help("choose another folder with `--out`"))]
pub struct Overwrite {
    /// The input file one of the benchmark's outputs would replace.
    pub path: PathBuf,
}

impl Bench<'_> {
    /// The names of the runs, in table order: the baseline, then the configurations.
    fn method_names(&self) -> impl Iterator<Item = &str> {
        std::iter::once("BL").chain(self.configs.iter().map(|c| c.name.as_str()))
    }

    /// Fails when writing into `dir` would overwrite one of `inputs`.
    ///
    /// # Errors
    /// The first planned file that is one of the inputs.
    pub fn check_out(&self, dir: &Path, inputs: &[&Path]) -> Result<(), Overwrite> {
        match artifacts::planned_files(dir, self.method_names())
            .into_iter()
            .find(|file| crate::format::output::is_same_file(file, inputs))
        {
            Some(path) => Err(Overwrite { path }),
            None => Ok(()),
        }
    }

    /// The baseline and every configuration as methods run by the `gridlore`
    /// binary `exe` in a child process each, and the checker's warnings.
    ///
    /// # Errors
    /// A configuration's overrides (with the extra ones) do not check.
    pub fn methods(&self, exe: &Path) -> Result<Methods, LoadFailure> {
        let mut methods: Vec<Box<dyn Method>> = vec![Box::new(Isolated::baseline("BL", exe.to_owned()))];
        let mut warnings = Vec::new();
        for c in &self.configs {
            let mut overrides = c.overrides();
            overrides.extend_from_slice(self.extra);
            let (method, w) = Isolated::rules(c.name.as_str(), &overrides, exe.to_owned())?;
            methods.push(Box::new(method));
            warnings.extend(w);
        }
        Ok(Methods { methods, warnings })
    }

    /// Runs `methods` on the map; `progress` is told each method's name before it starts.
    ///
    /// # Errors
    /// The first method that fails.
    pub fn run(&self, methods: &Methods, progress: impl FnMut(&str)) -> Result<Vec<Run>, RunError> {
        run_methods(self.input, self.truth, &methods.refs(), &At::Map, progress)
    }

    /// The table with the notes and the legend under it.
    pub fn report(&self, runs: &[Run]) -> String {
        let mut text = table::markdown(runs);
        text.push('\n');
        for note in &self.notes {
            text.push_str(note);
            text.push('\n');
        }
        text.push_str(&table::legend(&self.configs, self.input.width(), runs));
        if !self.extra.is_empty() {
            let set: Vec<String> = self.extra.iter().map(|(k, v)| format!("{k}={v}")).collect();
            text.push_str(&format!("Every configuration also sets {}.\n", set.join(", ")));
        }
        text
    }

    /// Writes the table, the JSON summary, the maps and the sheet into `dir`.
    ///
    /// # Errors
    /// The first file that cannot be written.
    pub fn write(&self, dir: &Path, runs: &[Run], text: &str) -> Result<Vec<PathBuf>, artifacts::ArtifactError> {
        let ex = artifacts::Experiment {
            name: self.name,
            input: self.input,
            truth: self.truth,
            configs: &self.configs,
            runs,
            table_text: text,
            sheet_methods: self.sheet_methods,
        };
        artifacts::write_all(dir, &ex)
    }
}
