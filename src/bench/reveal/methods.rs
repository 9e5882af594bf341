//! What `bench reveal` compares: the paper's baseline filter, the larger-mass
//! filter, and rule programs reading the thinned masses.

use super::case::LogCase;
use crate::derive::{derive, DeriveOptions};
use crate::ir::Program;
use crate::map::evidence::Evidence;
use crate::map::CategoricalMap;
use std::sync::Arc;

/// One way of deriving the thinned map.
#[derive(Clone, Debug)]
pub enum RevealMethod {
    /// The paper's neighbourhood majority on the categorized map (SEMANTICS §6).
    Baseline,
    /// Every uncertain cell to the side of larger mass (SEMANTICS §9.3).
    LargerMass,
    /// A checked rule program, its `mass(...)` tests reading the thinned masses.
    Rules {
        /// Its name in tables (the file's name).
        name: String,
        /// The program.
        program: Box<Program>,
    },
}

/// A method failed on a log.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("`{method}` on `{log}`: {reason}")]
#[diagnostic(
    code(gridlore::bench::reveal_method),
    help("`gridlore solve` on the thinned map with the same rules shows the problem in full")
)]
pub struct RevealMethodError {
    /// The method.
    pub method: String,
    /// The log.
    pub log: String,
    /// What went wrong.
    pub reason: String,
}

impl RevealMethodError {
    /// The error of `method` on `log`.
    pub fn new(method: &str, log: &str, reason: String) -> RevealMethodError {
        RevealMethodError { method: method.to_owned(), log: log.to_owned(), reason }
    }
}

impl RevealMethod {
    /// Its name in tables, JSON and file names.
    pub fn name(&self) -> &str {
        match self {
            RevealMethod::Baseline => "baseline",
            RevealMethod::LargerMass => "larger-mass",
            RevealMethod::Rules { name, .. } => name,
        }
    }

    /// The derived thinned map of `case`.
    ///
    /// # Errors
    /// The program's derivation fails on it.
    pub fn derive(&self, case: &LogCase, options: &DeriveOptions) -> Result<CategoricalMap, RevealMethodError> {
        let input = case.thinned.map(|m| m.categorize());
        match self {
            RevealMethod::Baseline => Ok(crate::eval::baseline(&input)),
            RevealMethod::LargerMass => Ok(crate::eval::larger_mass::larger_mass(&case.thinned)),
            RevealMethod::Rules { name, program } => {
                let mut options = options.clone();
                options.evidence = Some(Arc::new(Evidence::of_masses(&case.thinned)));
                derive(program, &input, &options)
                    .map(|d| d.derived)
                    .map_err(|e| RevealMethodError::new(name, &case.name, e.to_string()))
            }
        }
    }
}
