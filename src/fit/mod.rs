//! Learning parameter values from ground truth: `gridlore fit`.
//!
//! The fit searches the parameters declared with a range for the values whose
//! exact derivations score best on training maps with known ground truth. The
//! method is a compass search (a generating-set direct search: Kolda, Lewis and
//! Torczon, "Optimization by direct search: new perspectives on some classical
//! and modern methods", SIAM Review 45(3), 2003, §3): from the current values
//! it derives the training maps for every one-parameter step up and down, moves
//! to the best step that improves the objective, and halves the steps when none
//! does. It needs no gradient: the objective (ACC, CorD, ...) is a step function
//! of the weights, and every score is that of an exact MaxSAT optimum, so a
//! score never reflects a solver's luck. Seeded restarts from random values
//! within the ranges escape a local optimum when asked. SEMANTICS §5.1 gives
//! the exact rules; [`mod@write`] turns the result into a rules file.

pub mod objective;
mod search;
pub mod space;
pub mod write;

use crate::check::{self, LoadFailure, Root};
use crate::derive::DeriveOptions;
use crate::eval::metrics::{Counts, ShapeMismatch};
use crate::ir::Value;
use crate::map::evidence::Evidence;
use crate::map::CategoricalMap;
pub use objective::Objective;
pub use space::{Knob, KnobError};
use std::sync::Arc;
use std::time::Duration;

/// One map with its ground truth.
#[derive(Clone, Debug)]
pub struct Example {
    /// Its name in reports (the file it came from).
    pub name: String,
    /// The fused map.
    pub input: CategoricalMap,
    /// The fused masses, when the map came as a mass map (for `mass(...)` in rules).
    pub evidence: Option<Arc<Evidence>>,
    /// The ground truth: e or o where known (other cells are not scored).
    pub truth: CategoricalMap,
}

/// How [`fit`] searches.
#[derive(Clone, Debug)]
pub struct FitOptions {
    /// The figure maximised on the pooled training maps.
    pub objective: Objective,
    /// A candidate may lower the training CorD at most this many percentage points
    /// below that of the starting values (ACC alone would reward deciding nothing).
    pub max_cord_loss: f64,
    /// Whether that bound holds for the pooled training maps or for each of them.
    pub cord_guard: CordGuard,
    /// Wall-clock time for the search; `None`: until it converges.
    pub budget: Option<Duration>,
    /// At most this many rounds (steps tried from one point), over all restarts.
    pub max_rounds: Option<usize>,
    /// Searches from seeded random values after the one from the declared defaults.
    pub restarts: usize,
    /// Seed of the restarts' random values.
    pub seed: u64,
    /// Fit only these parameters (each must have a range); empty: every ranged parameter.
    pub only: Vec<String>,
    /// Derivations running at once (0: one per core); each derivation uses one thread.
    pub threads: usize,
    /// The precision p at which [`Objective::Precise`] breaks even (a wrong cell costs p / (1 − p) right ones).
    pub precision_floor: f64,
    /// How every map is derived (its solver threads are set to one).
    pub derive: DeriveOptions,
}

impl Default for FitOptions {
    fn default() -> FitOptions {
        FitOptions {
            objective: Objective::Acc,
            max_cord_loss: 1.0,
            cord_guard: CordGuard::EachMap,
            budget: None,
            max_rounds: None,
            restarts: 0,
            seed: 1,
            only: Vec::new(),
            threads: 0,
            precision_floor: objective::DEFAULT_PRECISION_FLOOR,
            derive: DeriveOptions::default(),
        }
    }
}

/// Where [`FitOptions::max_cord_loss`] applies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum CordGuard {
    /// Every training map keeps its CorD within the bound: a gain on one map does not pay for a loss on another.
    #[default]
    EachMap,
    /// The pooled CorD of the training maps stays within the bound.
    Pooled,
}

/// What a fit found.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Fit {
    /// The objective maximised.
    pub objective: Objective,
    /// The CorD guard, in percentage points ([`FitOptions::max_cord_loss`]).
    pub max_cord_loss: f64,
    /// The precision floor of [`Objective::Precise`] ([`FitOptions::precision_floor`]).
    pub precision_floor: f64,
    /// Where the guard applies.
    pub cord_guard: CordGuard,
    /// Every parameter searched, in declaration order.
    pub knobs: Vec<KnobResult>,
    /// The training maps scored with the starting and the fitted values.
    pub train: Vec<MapResult>,
    /// The validation maps scored with the starting and the fitted values (never used to choose).
    pub validate: Vec<MapResult>,
    /// Rounds of the search, over all restarts.
    pub rounds: usize,
    /// Distinct parameter settings scored on the training maps.
    pub candidates: usize,
    /// Settings that could not be scored (a hard rule infeasible, say), with the first reason.
    pub failed: usize,
    /// Why the first failed setting failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_failure: Option<String>,
    /// Why the search ended.
    pub stop: Stop,
    /// Restarts done after the search from the defaults.
    pub restarts: usize,
    /// The seed of the restarts.
    pub seed: u64,
    /// Wall-clock seconds of the whole fit.
    pub seconds: f64,
}

/// One parameter's part of a [`Fit`].
#[derive(Clone, Debug, serde::Serialize)]
pub struct KnobResult {
    /// The parameter.
    pub name: String,
    /// The lowest value of its range.
    #[serde(serialize_with = "as_text")]
    pub low: Value,
    /// The highest value of its range.
    #[serde(serialize_with = "as_text")]
    pub high: Value,
    /// Its value before the fit (default, `override` or `--set`).
    #[serde(serialize_with = "as_text")]
    pub start: Value,
    /// Its fitted value.
    #[serde(serialize_with = "as_text")]
    pub fitted: Value,
    /// Every value it took in a scored setting, ascending.
    #[serde(serialize_with = "all_as_text")]
    pub tried: Vec<Value>,
}

/// One map scored before and after.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MapResult {
    /// The map's name.
    pub name: String,
    /// Its counts with the starting values.
    pub before: Counts,
    /// Its counts with the fitted values.
    pub after: Counts,
}

/// Why the search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// No step improves at the finest steps: a local optimum of the compass search.
    Converged,
    /// The time budget ran out (the round under way was dropped).
    Budget,
    /// The round limit was reached.
    Rounds,
    /// Every setting tried besides the start failed (e.g. each needed more memory than allowed): the ranges were not
    /// searched, and the start is kept.
    Unsearched,
}

impl Stop {
    /// `converged`, `budget`, `rounds` or `unsearched`, as in `--json`.
    pub fn name(self) -> &'static str {
        match self {
            Stop::Converged => "converged",
            Stop::Budget => "budget",
            Stop::Rounds => "rounds",
            Stop::Unsearched => "unsearched",
        }
    }
}

fn as_text<S: serde::Serializer>(v: &Value, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(v)
}

fn all_as_text<S: serde::Serializer>(v: &[Value], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(ToString::to_string))
}

/// Why [`fit`] gave no result.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum FitError {
    /// The program does not check.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Program(#[from] Box<LoadFailure>),
    /// Nothing to fit.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Knobs(#[from] KnobError),
    /// No training map.
    #[error("no training map: give at least one `--train MAP:TRUTH`")]
    #[diagnostic(code(gridlore::fit::no_training_map))]
    NoTraining,
    /// A map and its truth differ in shape.
    #[error("`{name}`: {source}")]
    #[diagnostic(code(gridlore::fit::shape), help("the map and its ground truth must cover the same cells"))]
    Shape {
        /// The map.
        name: String,
        /// The shapes.
        source: ShapeMismatch,
    },
    /// The training maps have no cell to score.
    #[error("the training maps have no cell to score: none is uncertain (Θ or ∅) in the map and known (e or o) in the truth")]
    #[diagnostic(
        code(gridlore::fit::nothing_to_score),
        help("a fit learns from uncertain cells whose truth is known: give maps with unknown or conflicting cells")
    )]
    NothingToScore,
    /// The starting or the fitted values cannot derive a map.
    #[error("`{name}` with the {which} values: {reason}")]
    #[diagnostic(
        code(gridlore::fit::map_failed),
        help("`gridlore solve` on this map with the same rules shows the problem in full")
    )]
    Map {
        /// The map.
        name: String,
        /// `starting` or `fitted`.
        which: &'static str,
        /// Why its derivation failed.
        reason: String,
    },
}

/// A progress report from [`fit`].
#[derive(Clone, Copy, Debug)]
pub enum Progress {
    /// A round starts: `derivations` maps are queued for it.
    Round {
        /// The round, from 1.
        round: usize,
        /// The step level, 0 coarsest.
        level: u32,
        /// Derivations queued in this round.
        derivations: usize,
        /// The best score so far.
        best: Option<f64>,
    },
    /// One derivation finished.
    Derived,
}

/// Fits the ranged parameters of the program read from `roots` (with `overrides`
/// as `--set`) to the `train` maps, scoring `validate` before and after.
///
/// # Errors
/// The program does not check or has no ranged parameter, a map's truth has
/// another shape, nothing is scored, or the starting values fail on a map.
pub fn fit(
    roots: &[Root],
    overrides: &[(String, String)],
    train: &[Example],
    validate: &[Example],
    options: &FitOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Fit, FitError> {
    let start = std::time::Instant::now();
    let program = check::load_roots(roots, overrides).map_err(Box::new)?.program;
    let knobs = space::knobs(&program, &options.only)?;
    if train.is_empty() {
        return Err(FitError::NoTraining);
    }
    for e in train.iter().chain(validate) {
        crate::eval::metrics::count(&e.input, &e.input, &e.truth)
            .map_err(|source| FitError::Shape { name: e.name.clone(), source })?;
    }
    let values: Vec<Value> =
        knobs.iter().map(|k| program.params.iter().find(|p| p.name == k.name).map_or(k.low, |p| p.value)).collect();
    let mut s = search::Search::new(roots, overrides, &knobs, options, progress);
    let outcome = s.run(values.clone(), train, validate, start)?;
    let results = knobs
        .iter()
        .enumerate()
        .map(|(i, k)| KnobResult {
            name: k.name.clone(),
            low: k.low,
            high: k.high,
            start: values[i],
            fitted: outcome.best[i],
            tried: s.tried(i),
        })
        .collect();
    Ok(Fit {
        objective: options.objective,
        max_cord_loss: options.max_cord_loss,
        precision_floor: options.precision_floor,
        cord_guard: options.cord_guard,
        knobs: results,
        train: outcome.train,
        validate: outcome.validate,
        rounds: outcome.rounds,
        candidates: s.scored(),
        failed: s.failed(),
        first_failure: s.first_failure(),
        stop: outcome.stop,
        restarts: outcome.restarts,
        seed: options.seed,
        seconds: start.elapsed().as_secs_f64(),
    })
}

impl Fit {
    /// The pooled training counts with the starting and the fitted values.
    pub fn train_pooled(&self) -> (Counts, Counts) {
        pooled_pair(&self.train)
    }

    /// The pooled validation counts with the starting and the fitted values.
    pub fn validate_pooled(&self) -> (Counts, Counts) {
        pooled_pair(&self.validate)
    }

    /// The fitted value of every searched parameter, as `--set NAME=VALUE` pairs.
    pub fn overrides(&self) -> Vec<(String, String)> {
        self.knobs.iter().map(|k| (k.name.clone(), k.fitted.to_string())).collect()
    }
}

fn pooled_pair(maps: &[MapResult]) -> (Counts, Counts) {
    (objective::pooled(maps.iter().map(|m| &m.before)), objective::pooled(maps.iter().map(|m| &m.after)))
}
