//! Every method on one map, one run at a time, so that the time and the peak
//! memory of a run belong to it alone.

use super::memory::MemoryUse;
use super::method::{measure, Measurement, Method, MethodError};
use crate::eval::metrics::{self, Metrics, ShapeMismatch};
use crate::map::CategoricalMap;
use std::fmt;

/// One method's result on one map.
#[derive(Clone, Debug)]
pub struct Run {
    /// The method's table label (`BL`, `BK`, `C1_a`).
    pub method: String,
    /// The map the method derived, of the input's size.
    pub derived: CategoricalMap,
    /// The quality criteria of `derived` against the ground truth (SEMANTICS §5).
    pub metrics: Metrics,
    /// Wall-clock seconds of `derive`.
    pub seconds: f64,
    /// Peak RSS of the process during the run, and how far the run raised it
    /// (the peak is reset before each run where Linux allows it); for a method
    /// run in a child process, that process's own figures.
    pub memory: MemoryUse,
}

/// Which map a run was on, for error messages.
#[derive(Clone, Debug, PartialEq)]
pub enum At {
    /// The one map of a real-map benchmark: nothing to add.
    Map,
    /// A case of the Table 2 benchmark.
    Case {
        /// The structure's name.
        structure: String,
        /// The requested uncertainty fraction (0.05 = 5 %).
        level: f64,
        /// The repetition, 0-based.
        repetition: u32,
    },
}

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            At::Map => Ok(()),
            At::Case { structure, level, repetition } => {
                write!(f, " on `{structure}` at {:.0} % uncertainty, repetition {repetition}", level * 100.0)
            }
        }
    }
}

/// A method failed, or returned a map of the wrong shape.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum RunError {
    /// The method's own error: `FnMethod::new("BAD", |_| Err("gave up".into()))`.
    #[error("method `{method}` failed{at}")]
    #[diagnostic(code(gridlore::bench::method))]
    Method {
        /// The failing method's label.
        method: String,
        /// The map it ran on.
        at: At,
        /// The method's own error.
        #[source]
        source: MethodError,
    },
    /// The derived map's size differs from the input's: a method returning a 1 × 1 map.
    #[error("method `{method}` returned a map of the wrong shape{at}")]
    #[diagnostic(code(gridlore::bench::shape))]
    Shape {
        /// The method's label.
        method: String,
        /// The map it ran on.
        at: At,
        /// The two sizes that differ.
        #[source]
        source: ShapeMismatch,
    },
}

/// Runs `methods` in order on `input`, evaluating each against `truth`;
/// `progress` is told the name of each method before it starts.
///
/// # Errors
/// The first method that fails or returns a map of another shape; `at` names the map.
pub fn run_methods(
    input: &CategoricalMap,
    truth: &CategoricalMap,
    methods: &[&dyn Method],
    at: &At,
    mut progress: impl FnMut(&str),
) -> Result<Vec<Run>, RunError> {
    let mut runs = Vec::with_capacity(methods.len());
    for method in methods {
        let name = method.name().to_owned();
        progress(&name);
        let (derived, Measurement { seconds, memory }) = measure(*method, input)
            .map_err(|source| RunError::Method { method: name.clone(), at: at.clone(), source })?;
        let metrics = metrics::evaluate(input, &derived, truth).map_err(|source| RunError::Shape {
            method: name.clone(),
            at: at.clone(),
            source,
        })?;
        runs.push(Run { method: name, derived, metrics, seconds, memory });
    }
    Ok(runs)
}
