//! Derivation methods compared by the benchmarks, as values.
//!
//! A method turns a categorical fused map Y into a derived map D of the same
//! shape. The baseline filter is one; the MaxSAT solver over the office rules
//! is another (wired in by the command line).

use super::memory::MemoryUse;
use crate::map::CategoricalMap;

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
    fn derive_measured(&self, input: &CategoricalMap) -> Result<(CategoricalMap, Option<SelfMeasured>), MethodError> {
        self.derive(input).map(|d| (d, None))
    }
}

/// Time and memory a method measured of itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SelfMeasured {
    pub seconds: f64,
    pub memory: MemoryUse,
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
