//! `gridlore bench reveal`: judging derivations on real logs without ground truth
//! (SEMANTICS §9). Each log is mapped whole and thinned ([`Thinning`](crate::mapping::Thinning)) on the whole
//! log's grid; every method derives the thinned map, and the cells the thinned map
//! left uncertain and the full map observes are the truth.
//!
//! | concern | module |
//! |---|---|
//! | a log mapped whole and thinned on one grid | [`case`] |
//! | the methods: both filters and rule programs | [`methods`] |
//! | the table | [`table`] |
//! | table, JSON and pictures on disk | [`artifacts`] |

pub mod artifacts;
pub mod case;
pub mod methods;
pub mod table;

pub use case::{map_case, LogCase};
pub use methods::{RevealMethod, RevealMethodError};

use crate::derive::DeriveOptions;
use crate::eval::reveal::{self, RevealScore};
use crate::map::CategoricalMap;
use rayon::prelude::*;

/// One method on one log.
#[derive(Clone, Debug)]
pub struct RevealRun {
    /// The method's name.
    pub method: String,
    /// The derived thinned map.
    pub derived: CategoricalMap,
    /// Its score against the full map.
    pub score: RevealScore,
}

/// Every method on every log: `runs[log][method]`, in the order given. The
/// derivations run in parallel on the current rayon pool, one solver thread
/// each; `progress` is told each finished run's log and method names.
///
/// # Errors
/// The first method (in log, then method order) that fails.
pub fn run_all(
    cases: &[LogCase],
    methods: &[RevealMethod],
    options: &DeriveOptions,
    progress: &(dyn Fn(&str, &str) + Sync),
) -> Result<Vec<Vec<RevealRun>>, RevealMethodError> {
    let mut options = options.clone();
    options.solve.threads = 1;
    let jobs: Vec<(usize, usize)> = (0..cases.len()).flat_map(|c| (0..methods.len()).map(move |m| (c, m))).collect();
    let done: Vec<Result<RevealRun, RevealMethodError>> = jobs
        .par_iter()
        .map(|&(c, m)| {
            let (case, method) = (&cases[c], &methods[m]);
            let derived = method.derive(case, &options)?;
            let score = reveal::score(&case.thinned, &derived, &case.full)
                .map_err(|e| RevealMethodError::new(method.name(), &case.name, e.to_string()))?;
            progress(&case.name, method.name());
            Ok(RevealRun { method: method.name().to_owned(), derived, score })
        })
        .collect();
    let mut runs: Vec<Vec<RevealRun>> = cases.iter().map(|_| Vec::with_capacity(methods.len())).collect();
    for (&(c, _), run) in jobs.iter().zip(done) {
        runs[c].push(run?);
    }
    Ok(runs)
}
