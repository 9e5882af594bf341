//! Derivation methods compared by the benchmarks, as values.
//!
//! A method turns a categorical fused map Y into a derived map D of the same
//! shape. The baseline filter is one ([`Baseline`]); a rule program solved to
//! the proven optimum is another ([`Rules`], the paper's BK).

use super::memory::{self, MemoryUse};
use crate::check::{self, CheckWarning, LoadFailure};
use crate::derive::{derive, DeriveOptions};
use crate::ir::Program;
use crate::map::CategoricalMap;
use std::time::Instant;

/// The error a method may return; boxed so any method's own error type fits.
pub type MethodError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// A way of deriving a map from a fused map.
pub trait Method {
    /// The short label of the benchmark tables (`BL`, `BK`).
    fn name(&self) -> &str;
    /// Derives D from Y; D must have Y's shape.
    ///
    /// # Errors
    /// When the method gives no map, as a [`MethodError`]: for [`Rules`], the `DeriveError` of [`derive()`] or a run
    /// that stopped before proving the optimum; [`Baseline`] never fails.
    fn derive(&self, input: &CategoricalMap) -> Result<CategoricalMap, MethodError>;
    /// Derives D and, for a method that runs where the caller cannot measure
    /// it (a child process), its own seconds and memory. By default the
    /// caller measures: `None`.
    ///
    /// # Errors
    /// Those of [`Method::derive`]; a method run in a child process (`Isolated`) also fails when the child cannot be
    /// started or exits unsuccessfully, or its measurement or derived map does not read.
    fn derive_self_measured(
        &self,
        input: &CategoricalMap,
    ) -> Result<(CategoricalMap, Option<Measurement>), MethodError> {
        self.derive(input).map(|d| (d, None))
    }
}

/// The methods a benchmark compares, in table order, and the checker's
/// warnings about the rule overrides they were built with.
pub struct Methods {
    /// The methods, in table order.
    pub methods: Vec<Box<dyn Method>>,
    /// The checker's warnings about the overrides, to show the user.
    pub warnings: Vec<CheckWarning>,
}

impl Methods {
    /// The methods as the runners take them.
    pub fn refs(&self) -> Vec<&dyn Method> {
        self.methods.iter().map(|m| m.as_ref()).collect()
    }
}

/// What one derivation took: wall-clock seconds and peak memory.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Measurement {
    /// Wall-clock seconds of the derivation.
    pub seconds: f64,
    /// Peak RSS during it and how far it rose, in bytes.
    pub memory: MemoryUse,
}

/// Derives with `method` and measures the derivation: the method's own
/// figures where it reports them, else the time and peak memory of this
/// process around the call (the peak reset before it where Linux allows).
///
/// # Errors
/// The method's own [`MethodError`] from [`Method::derive_self_measured`], passed on unchanged.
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
        Ok(crate::eval::baseline(input))
    }
}

/// A rule program as a method (the paper's BK with the office rules): each
/// map derived to the proven optimum. A run that stops before proving it is
/// an error, since a table of unproven results would compare nothing.
pub struct Rules {
    label: String,
    program: Program,
    options: DeriveOptions,
}

impl Rules {
    /// `program` as a method labelled `label`, derived with the default options (no timeout, no memory limit).
    pub fn new(label: impl Into<String>, program: Program) -> Rules {
        Rules { label: label.into(), program, options: DeriveOptions::default() }
    }

    /// The paper's BK: the built-in office rules with `overrides` applied (a
    /// later override of the same name wins), and the checker's warnings.
    ///
    /// # Errors
    /// The overrides do not check (an unknown parameter, a value of the wrong type).
    pub fn office(
        label: impl Into<String>,
        overrides: &[(String, String)],
    ) -> Result<(Rules, Vec<CheckWarning>), LoadFailure> {
        let checked = check::load(crate::OFFICE_RULES_NAME, crate::OFFICE_RULES, overrides)?;
        Ok((Rules::new(label, checked.program), checked.warnings))
    }
}

impl Method for Rules {
    fn name(&self) -> &str {
        &self.label
    }

    fn derive(&self, input: &CategoricalMap) -> Result<CategoricalMap, MethodError> {
        let d = derive(&self.program, input, &self.options)?;
        if !d.optimal {
            return Err("the solver stopped before proving the optimum".into());
        }
        Ok(d.derived)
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
    /// A method labelled `name` that derives with the closure `derive`.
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
