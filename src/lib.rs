//! gridlore: expert rules over evidential occupancy grid maps, compiled to
//! weighted CNF and solved to the exact MaxSAT optimum.
//!
//! The pipeline, one module per stage:
//!
//! ```text
//! .rules text ──parse──▶ ast ──check──▶ ir::Program
//! fused map + ir::Program ──ground──▶ ground instances ──lower──▶ cnf::WeightedCnf
//! weighted CNF ──solve──▶ assignment ──derive──▶ derived map ──explain──▶ reasons per cell
//! ```
//!
//! Beside it: the canonical layout of `.rules` text ([`mod@fmt`]), a language
//! server for editors (`lsp`, with the `lsp` feature), the playground's web page (`serve`, with the
//! `serve` feature), the map
//! model ([`map`]), its file formats and atomic output ([`mod@format`]),
//! pictures ([`render`]), mapping laser logs ([`mapping`]), generators
//! ([`generate`]), the paper's metrics and baseline ([`eval`]) and the
//! benchmarks ([`mod@bench`]).
//!
//! The front door is [`derive()`]: rules as text and a fused map in, the derived map out.
//!
//! ```
//! let map = gridlore::format::text::parse_text_map(".....\n.....\n..?..\n.....\n.....\n")?;
//! let derivation = gridlore::derive(gridlore::OFFICE_RULES, &map)?;
//! // An unknown cell surrounded by free space is free.
//! assert_eq!(*derivation.derived.get(gridlore::Cell::new(2, 2)), gridlore::State::Empty);
//! assert!(derivation.optimal);
//! # Ok::<(), gridlore::Error>(())
//! ```

pub mod ast;
pub mod bench;
pub mod check;
pub mod cnf;
pub mod deadline;
pub mod derive;
pub mod diag;
pub mod eval;
pub mod expect;
pub mod explain;
pub mod fit;
pub mod fmt;
pub mod format;
pub mod generate;
pub mod ground;
pub mod ir;
pub mod lower;
#[cfg(feature = "lsp")]
pub mod lsp;
pub mod map;
pub mod mapping;
pub mod parse;
pub mod render;
pub mod report;
#[cfg(feature = "serve")]
pub mod serve;
pub mod session;
pub mod solve;
pub mod tile;

pub use check::Checked;
pub use derive::{Derivation, DeriveOptions};
pub use ir::Program;
pub use map::{CategoricalMap, Cell, Mass, MassMap, State};

/// The paper's four rules, used whenever no `--rules` file is given.
pub const OFFICE_RULES: &str = include_str!("../rules/office.rules");

/// The name [`OFFICE_RULES`] carries in diagnostics.
pub const OFFICE_RULES_NAME: &str = "office.rules (built in)";

/// The paper's rules with the ranges a fit searches (`include office` and
/// `override param ... in LOW..HIGH`): what `gridlore fit` fits without `--rules`.
pub const OFFICE_FIT_RULES: &str = include_str!("../rules/office-fit.rules");

/// The name [`OFFICE_FIT_RULES`] carries in diagnostics.
pub const OFFICE_FIT_RULES_NAME: &str = "office-fit.rules (built in)";

/// Any error of the library, each with its diagnostic (code, message, help
/// and, for rules, the source span) passed through unchanged.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum Error {
    /// The rule program does not parse or check: `derive("rule r { }", &map)`.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Rules(Box<check::LoadFailure>),
    /// A map file cannot be read or written: `format::read_map("missing.map")`.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Format(Box<format::FormatError>),
    /// Grounding, solving or checking the result failed: a hard rule the fused map contradicts.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Derive(Box<derive::DeriveError>),
}

impl From<check::LoadFailure> for Error {
    fn from(e: check::LoadFailure) -> Error {
        Error::Rules(Box::new(e))
    }
}

impl From<format::FormatError> for Error {
    fn from(e: format::FormatError) -> Error {
        Error::Format(Box::new(e))
    }
}

impl From<derive::DeriveError> for Error {
    fn from(e: derive::DeriveError) -> Error {
        Error::Derive(Box::new(e))
    }
}

/// Checks `rules` (the text of a `.rules` program) and derives `map` with the
/// default options: the exact optimum, every cell judged again before it is reported.
///
/// # Errors
/// [`Error::Rules`] with every error of the program, or [`Error::Derive`].
pub fn derive(rules: &str, map: &CategoricalMap) -> Result<Derivation, Error> {
    let checked = check::load("rules", rules, &[])?;
    Ok(derive::derive(&checked.program, map, &DeriveOptions::default())?)
}
