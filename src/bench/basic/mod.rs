//! The paper's Table 2: the basic office structures with seeded uncertainty,
//! every method on every map, averaged over the seeds.
//!
//! | concern | module |
//! |---|---|
//! | the 15 × 15 ground truths | [`mod@structures`] |
//! | seeded Θ/∅ insertion | [`crate::generate::uncertainty`] |
//! | averaging per (structure, level, method) and over levels | [`summary`] |
//! | the Markdown table | [`table`] |
//! | the output folder (pictures in [`crate::render`]) | [`artifacts`] |

pub mod artifacts;
pub mod structures;
pub mod summary;
pub mod table;

pub use structures::{default_wall_len, structures, Structure, SIZE};
pub use summary::{means, summarise, Row};

use super::method::{Baseline, Method, Methods, Rules};
use super::run::{run_methods, At, Run, RunError};
use crate::check::LoadFailure;
use crate::format::FormatError;
use crate::generate::rng::mix_seed;
use crate::generate::uncertainty::{self, Params};
use crate::map::CategoricalMap;
use std::path::{Path, PathBuf};

/// One benchmark map: a ground truth with seeded uncertainty inserted.
#[derive(Clone, Debug)]
pub struct Case {
    /// The structure's name (a file stem for user-supplied ground truths).
    pub structure: String,
    /// The requested uncertainty fraction.
    pub level: f64,
    /// The repetition, 0-based.
    pub repetition: u32,
    /// The seed of the uncertainty insertion.
    pub seed: u64,
    /// The ground truth the derived maps are judged against.
    pub truth: CategoricalMap,
    /// The fused map the methods derive from: `truth` with the seeded Θ/∅ cells.
    pub input: CategoricalMap,
}

/// Builds `repetitions` cases for every ground truth and level. The seed of
/// each case depends only on the structure's position, the level's position
/// and the repetition, so adding repetitions keeps the earlier maps.
pub fn cases(truths: &[(String, CategoricalMap)], levels: &[f64], repetitions: u32, base: &Params) -> Vec<Case> {
    let mut out = Vec::new();
    for (si, (name, truth)) in truths.iter().enumerate() {
        for (li, &level) in levels.iter().enumerate() {
            let params = Params { fraction: level, ..*base };
            for repetition in 0..repetitions {
                let seed = mix_seed(&[si as u64, li as u64, u64::from(repetition)]);
                out.push(Case {
                    structure: name.clone(),
                    level,
                    repetition,
                    seed,
                    truth: truth.clone(),
                    input: uncertainty::insert(truth, &params, seed),
                });
            }
        }
    }
    out
}

/// Every method's run on one case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    /// The case the methods ran on.
    pub case: Case,
    /// One run per method, in the order the methods were given.
    pub runs: Vec<Run>,
}

/// Runs every method on every case, one run at a time (so that time and peak
/// memory belong to a single run); `progress` is called after each case.
///
/// # Errors
/// The first method that fails, with the case it failed on.
pub fn run(cases: Vec<Case>, methods: &[&dyn Method], mut progress: impl FnMut()) -> Result<Vec<CaseResult>, RunError> {
    let mut results = Vec::with_capacity(cases.len());
    for case in cases {
        let at = At::Case { structure: case.structure.clone(), level: case.level, repetition: case.repetition };
        let runs = run_methods(&case.input, &case.truth, methods, &at, |_| {})?;
        results.push(CaseResult { case, runs });
        progress();
    }
    Ok(results)
}

/// BK's parameters: the bench's default wall window, then the user's overrides
/// (a later one of the same name wins).
pub fn bk_overrides(wall_len: u32, user: &[(String, String)]) -> Vec<(String, String)> {
    let mut all = vec![("wall_len".to_owned(), wall_len.to_string())];
    all.extend_from_slice(user);
    all
}

/// The methods compared, in table order: the baseline and BK with `overrides`,
/// and the checker's warnings about the overrides. Adding one is one line here.
///
/// # Errors
/// The overrides do not check.
pub fn methods(overrides: &[(String, String)]) -> Result<Methods, LoadFailure> {
    let (bk, warnings) = Rules::office("BK", overrides)?;
    Ok(Methods { methods: vec![Box::new(Baseline), Box::new(bk)], warnings })
}

/// A folder of ground truths cannot be used.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum TruthsError {
    /// The folder cannot be listed: `--truth-dir missing/`.
    #[error("cannot read the folder `{}`", path.display())]
    #[diagnostic(code(gridlore::bench::truth_dir))]
    ReadDir {
        /// The folder given (`--truth-dir`).
        path: PathBuf,
        /// The error of listing it or one of its entries.
        #[source]
        source: std::io::Error,
    },
    /// The folder holds no `.map` file.
    #[error("no `.map` files in `{}`", path.display())]
    #[diagnostic(code(gridlore::bench::no_truths), help("ground truths are text maps: `.` empty, `#` occupied"))]
    Empty {
        /// The folder given (`--truth-dir`).
        path: PathBuf,
    },
    /// One of the maps does not read.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Map(#[from] FormatError),
}

/// The `.map` files of `dir`, sorted by name, as (file stem, map).
///
/// # Errors
/// The folder cannot be listed, holds no `.map` file, or one of them does not read.
pub fn read_truths(dir: &Path) -> Result<Vec<(String, CategoricalMap)>, TruthsError> {
    let read_dir = |source| TruthsError::ReadDir { path: dir.to_owned(), source };
    let mut paths = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(read_dir)? {
        let path = entry.map_err(read_dir)?.path();
        if path.extension().is_some_and(|e| e == "map") {
            paths.push(path);
        }
    }
    paths.sort();
    if paths.is_empty() {
        return Err(TruthsError::Empty { path: dir.to_owned() });
    }
    paths
        .iter()
        .map(|p| {
            let name = p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            Ok((name, crate::format::read_categorical(p)?))
        })
        .collect()
}

/// The ground truths of `truth_dir`, or the built-in structures without one.
///
/// # Errors
/// As [`read_truths`].
pub fn truths(truth_dir: Option<&Path>) -> Result<Vec<(String, CategoricalMap)>, TruthsError> {
    match truth_dir {
        Some(dir) => read_truths(dir),
        None => Ok(structures().into_iter().map(|s| (s.name.to_owned(), s.truth)).collect()),
    }
}
