//! Derivation methods compared by the benchmarks, as values.
//!
//! A method turns a categorical fused map Y into a derived map D of the same
//! shape. The baseline filter is one; the MaxSAT solver over the office rules
//! is another (wired in by the command line).

use super::memory::{self, MemoryUse};
use crate::map::CategoricalMap;
use std::time::Instant;

/// The error a method may return; boxed so any method's own error type fits.
pub type MethodError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// A way of deriving a map from a fused map.
pub trait Method {
    /// The short label of the benchmark tables (`BL`, `BK`).
    fn name(&self) -> &str;
    /// Derives D from Y; D must have Y's shape.
    fn derive(&self, input: &CategoricalMap) -> Result<CategoricalMap, MethodError>;
    /// Derives D and, for a method that runs where the caller cannot measure
    /// it (a child process), its own seconds and memory. By default the
    /// caller measures: `None`.
    fn derive_self_measured(
        &self,
        input: &CategoricalMap,
    ) -> Result<(CategoricalMap, Option<Measurement>), MethodError> {
        self.derive(input).map(|d| (d, None))
    }
}

/// What one derivation took: wall-clock seconds and peak memory.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Measurement {
    pub seconds: f64,
    pub memory: MemoryUse,
}

/// Derives with `method` and measures the derivation: the method's own
/// figures where it reports them, else the time and peak memory of this
/// process around the call (the peak reset before it where Linux allows).
pub fn measure(method: &dyn Method, input: &CategoricalMap) -> Result<(CategoricalMap, Measurement), MethodError> {
    let probe = memory::start();
    let started = Instant::now();
    let (derived, own) = method.derive_self_measured(input)?;
    let measured =
        own.unwrap_or_else(|| Measurement { seconds: started.elapsed().as_secs_f64(), memory: probe.finish() });
    Ok((derived, measured))
}

/// The paper's baseline filter (`BL`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Baseline;

impl Method for Baseline {
    fn name(&self) -> &str {
        "BL"
    }

    fn derive(&self, input: &CategoricalMap) -> Result<CategoricalMap, MethodError> {
        Ok(super::baseline::baseline(input))
    }
}

/// Any closure `Fn(&CategoricalMap) -> Result<CategoricalMap, MethodError>`
/// with a name is a method, so that a solver can be wired in in one line:
/// `FnMethod::new("BK", move |y| solve(&program, y, &opts).map(|s| s.derived).map_err(Into::into))`.
pub struct FnMethod<F> {
    name: String,
    derive: F,
}

impl<F> FnMethod<F>
where
    F: Fn(&CategoricalMap) -> Result<CategoricalMap, MethodError>,
{
    pub fn new(name: impl Into<String>, derive: F) -> FnMethod<F> {
        FnMethod { name: name.into(), derive }
    }
}

impl<F> Method for FnMethod<F>
where
    F: Fn(&CategoricalMap) -> Result<CategoricalMap, MethodError>,
{
    fn name(&self) -> &str {
        &self.name
    }

    fn derive(&self, input: &CategoricalMap) -> Result<CategoricalMap, MethodError> {
        (self.derive)(input)
    }
}
