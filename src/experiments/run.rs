//! Every method on one map, one run at a time, so that the time and the peak
//! memory of a run belong to it alone.

use crate::eval::memory::MemoryUse;
use crate::eval::metrics::{self, Metrics, ShapeMismatch};
use crate::eval::{measure, Measurement, Method, MethodError};
use crate::map::CategoricalMap;

/// One method's result on the map.
#[derive(Clone, Debug)]
pub struct MapRun {
    pub method: String,
    pub derived: CategoricalMap,
    pub metrics: Metrics,
    /// Wall-clock seconds of `derive`.
    pub seconds: f64,
    /// Peak RSS of the process during the run, and how far the run raised it
    /// (the peak is reset before each run where Linux allows it); for a method
    /// run in a child process, that process's own figures.
    pub memory: MemoryUse,
}

/// A method failed, or returned a map of the wrong shape.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum RunError {
    #[error("method `{method}` failed")]
    #[diagnostic(code(gridlore::experiments::method))]
    Method {
        method: String,
        #[source]
        source: MethodError,
    },
    #[error("method `{method}` returned a map of the wrong shape")]
    #[diagnostic(code(gridlore::experiments::shape))]
    Shape {
        method: String,
        #[source]
        source: ShapeMismatch,
    },
}

/// Runs `methods` in order on `input`, evaluating each against `truth`;
/// `progress` is told the name of each method before it starts.
pub fn run_methods(
    input: &CategoricalMap,
    truth: &CategoricalMap,
    methods: &[&dyn Method],
    mut progress: impl FnMut(&str),
) -> Result<Vec<MapRun>, RunError> {
    let mut runs = Vec::with_capacity(methods.len());
    for method in methods {
        let name = method.name().to_owned();
        progress(&name);
        let (derived, Measurement { seconds, memory }) =
            measure(*method, input).map_err(|source| RunError::Method { method: name.clone(), source })?;
        let metrics = metrics::evaluate(input, &derived, truth)
            .map_err(|source| RunError::Shape { method: name.clone(), source })?;
        runs.push(MapRun { method: name, derived, metrics, seconds, memory });
    }
    Ok(runs)
}
