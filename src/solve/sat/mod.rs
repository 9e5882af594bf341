//! The SAT back-end under the MaxSAT loop: one small trait, so that OLL, the
//! encoding tests and the independent checkers run on any incremental solver
//! with assumptions.
//!
//! The default back-end is CaDiCaL through the `cadical` crate, which compiles
//! the C++ sources with `cc` only (no bindgen, so no libclang on a fresh
//! machine). The `batsat` feature adds BatSat, a pure-Rust MiniSat descendant,
//! as a second back-end chosen at run time (`--sat batsat`).

mod cadical;
pub use self::cadical::Cadical;
#[cfg(feature = "batsat")]
mod batsat;
#[cfg(feature = "batsat")]
pub use self::batsat::Batsat;

use super::Deadline;
use rustsat::encodings::CollectClauses;
use rustsat::types::Lit;

/// What one call to the SAT solver found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Answer {
    /// A model with every assumption true exists; it can be read with [`SatSolver::value`].
    Sat,
    /// No model satisfies the clauses under the assumptions; [`SatSolver::failed`] gives a core.
    Unsat,
    /// Stopped by the deadline.
    Interrupted,
}

/// An incremental SAT solver with assumptions; clauses also arrive through
/// [`CollectClauses`], so rustsat's encodings can write into it directly.
pub trait SatSolver: CollectClauses {
    /// A solver over variables `0..n_vars` (more may be added by clauses) that
    /// stops a search once `deadline` has passed.
    fn new(n_vars: u32, deadline: Deadline) -> Self;
    /// Adds a hard clause.
    fn add(&mut self, clause: &[Lit]);
    /// Searches for a model in which every assumption holds.
    fn solve_under(&mut self, assumptions: &[Lit]) -> Answer;
    /// The value of `lit` in the last model (false for a variable the solver never saw).
    fn value(&self, lit: Lit) -> bool;
    /// After [`Answer::Unsat`]: the assumptions that took part in the refutation (a core).
    fn failed(&mut self, assumptions: &[Lit]) -> Vec<Lit>;
}

/// The SAT back-ends compiled into this build.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Backend {
    /// CaDiCaL 1.9 (the `cadical` crate).
    #[default]
    Cadical,
    /// BatSat (pure Rust; the `batsat` feature).
    #[cfg(feature = "batsat")]
    Batsat,
}

impl Backend {
    /// Every back-end of this build, the default first.
    pub fn all() -> &'static [Backend] {
        &[
            Backend::Cadical,
            #[cfg(feature = "batsat")]
            Backend::Batsat,
        ]
    }

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Cadical => "cadical",
            #[cfg(feature = "batsat")]
            Backend::Batsat => "batsat",
        }
    }

    /// The back-end called `name`, if this build has it.
    pub fn from_name(name: &str) -> Option<Backend> {
        Backend::all().iter().copied().find(|b| b.name() == name)
    }
}

/// Runs `job` with a solver of the chosen back-end's type.
#[macro_export]
#[doc(hidden)]
macro_rules! with_backend {
    ($backend:expr, $s:ident => $job:expr) => {
        match $backend {
            $crate::solve::sat::Backend::Cadical => {
                type $s = $crate::solve::sat::Cadical;
                $job
            }
            #[cfg(feature = "batsat")]
            $crate::solve::sat::Backend::Batsat => {
                type $s = $crate::solve::sat::Batsat;
                $job
            }
        }
    };
}
