//! Solving: the exact MaxSAT optimum of a weighted CNF.
//!
//! The problem is split into independent components ([`components`]); tiny
//! components are enumerated ([`exhaustive`]), the others solved by OLL
//! ([`oll`]) on a SAT back-end ([`sat`]), in parallel. The sum of the
//! component optima is the optimum of the whole, exactly.

pub mod components;
pub mod exhaustive;
pub mod oll;
pub mod sat;

pub use crate::deadline::Deadline;

use crate::cnf::{Levels, WeightedCnf};
use rayon::prelude::*;
use std::time::Duration;

/// How [`solve`] runs: threads, timeout, decomposition and SAT back-end.
#[derive(Clone, Debug)]
pub struct SolveOptions {
    /// Worker threads; 0 means one per core.
    pub threads: usize,
    /// Stop after this long and return the best solution found.
    pub timeout: Option<Duration>,
    /// Solve independent components separately (exact either way).
    pub decompose: bool,
    /// The SAT solver under OLL.
    pub backend: sat::Backend,
}

/// The worker threads `requested` stands for: itself, or one per core for 0.
pub fn threads_or_cores(requested: usize) -> usize {
    match requested {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions { threads: 0, timeout: None, decompose: true, backend: sat::Backend::default() }
    }
}

/// Solves one component: by enumeration when it is tiny (the scaled weights
/// order solutions as the priority levels do), else by OLL level by level.
///
/// # Errors
/// [`oll::Infeasible`] when the component's hard clauses are unsatisfiable; a deadline that passes is no error.
pub fn solve_component(
    c: &components::Component,
    levels: &Levels,
    deadline: &Deadline,
    backend: sat::Backend,
) -> Result<oll::Outcome, oll::Infeasible> {
    if c.vars.len() <= exhaustive::MAX_VARS {
        exhaustive::solve(c)
            .map(|(model, cost)| oll::Outcome { model: Some(model), cost, lower_bound: cost })
            .ok_or(oll::Infeasible)
    } else {
        solve_by_oll(c, levels, deadline, backend)
    }
}

/// Solves one component by OLL on the chosen back-end.
///
/// # Errors
/// [`oll::Infeasible`] when the component's hard clauses are unsatisfiable; a deadline that passes is no error.
pub fn solve_by_oll(
    c: &components::Component,
    levels: &Levels,
    deadline: &Deadline,
    backend: sat::Backend,
) -> Result<oll::Outcome, oll::Infeasible> {
    crate::with_backend!(backend, S => oll::solve::<S>(c, levels, deadline))
}

/// The solution of a weighted CNF.
#[derive(Clone, Debug)]
pub struct Solution {
    /// Value of every variable.
    pub model: Vec<bool>,
    /// Cost of the model, the offset included.
    pub cost: u64,
    /// Proven lower bound on the optimum, the offset included.
    pub lower_bound: u64,
    /// True when `cost` is proven optimal.
    pub optimal: bool,
    /// Number of independent components solved.
    pub components: usize,
}

/// Why solving gave no solution.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum SolveError {
    /// No assignment satisfies the hard clauses, e.g. two hard rules asking one Θ cell to be both e and o.
    #[error("the hard rules contradict each other on this map: no assignment satisfies all of them")]
    #[diagnostic(
        code(gridlore::solve::infeasible),
        help("make one of the hard rules soft (give it a weight), or check its guard")
    )]
    Infeasible,
    /// The worker pool could not be built, e.g. when the OS refuses new threads (`ulimit -u`); gives the requested count (0: one per core).
    #[error("could not start {0} worker threads")]
    Threads(usize),
    /// An internal error: a lower bound above the cost of a model.
    #[error("internal error: the solver proved a lower bound of {lower_bound} for a model of cost {cost}")]
    #[diagnostic(
        code(gridlore::solve::unsound),
        help("this is a bug in gridlore; please report it with the map and the rules")
    )]
    Unsound {
        /// Cost of the model, the offset included.
        cost: u64,
        /// The lower bound claimed, above `cost`.
        lower_bound: u64,
    },
}

/// Whether component `k` has no soft literal (cells that no weighted instance
/// mentions) and `fallback` satisfies its hard clauses: every model is optimal
/// there, and the cells keep their fused states rather than take the first
/// model the solver finds (an unknown cell no rule touches stays unknown).
fn keeps_fallback(parts: &components::Partition, k: usize, cnf: &WeightedCnf, fallback: &[bool]) -> bool {
    let holds = |l: &rustsat::types::Lit| fallback.get(l.var().idx()).copied().unwrap_or(false) != l.is_neg();
    parts.soft(k).is_empty() && parts.hard(k).iter().all(|&i| cnf.hard[i as usize].iter().any(holds))
}

/// How one component of a decomposed solve came out.
pub(crate) enum Part {
    /// Nothing to write: no soft literal, and the fallback satisfies the hard clauses.
    Kept,
    /// Enumerated: the model as bits over the component's variables, and its cost.
    Bits(u32, u64),
    /// Solved by OLL.
    Solved(oll::Outcome),
}

impl Part {
    /// Writes the component's model over its variables `vars` (ascending, as the partition
    /// lists them) into `model`, and returns its lower bound (its cost when enumerated).
    pub(crate) fn write(self, vars: &[u32], model: &mut [bool]) -> u64 {
        match self {
            Part::Kept => 0,
            Part::Bits(a, cost) => {
                for (i, v) in vars.iter().enumerate() {
                    model[*v as usize] = a >> i & 1 == 1;
                }
                cost
            }
            Part::Solved(outcome) => {
                if let Some(m) = outcome.model {
                    for (i, v) in vars.iter().enumerate() {
                        model[*v as usize] = m[i];
                    }
                }
                outcome.lower_bound
            }
        }
    }
}

/// Solves component `k` of `parts` without copying it out unless it is large.
pub(crate) fn solve_part(
    parts: &components::Partition,
    k: usize,
    cnf: &WeightedCnf,
    fallback: &[bool],
    deadline: &Deadline,
    backend: sat::Backend,
) -> Result<Part, oll::Infeasible> {
    let hard = || parts.hard(k).iter().map(|&i| cnf.hard[i as usize].iter().map(|&l| parts.localize(l)));
    let vars = parts.vars(k);
    if keeps_fallback(parts, k, cnf, fallback) {
        return Ok(Part::Kept);
    }
    if vars.len() <= exhaustive::MAX_VARS {
        let soft = parts.soft(k).iter().map(|&i| (parts.localize(cnf.soft[i as usize].0), cnf.soft[i as usize].1));
        return exhaustive::solve_view(vars.len(), hard(), soft)
            .map(|(a, cost)| Part::Bits(a, cost))
            .ok_or(oll::Infeasible);
    }
    solve_by_oll(&parts.component(k, cnf.hard.iter().as_slice(), &cnf.soft), &cnf.levels, deadline, backend)
        .map(Part::Solved)
}

/// Solves `cnf` to optimality, or until the timeout. `fallback` gives the
/// value of every variable of a component the deadline cut off before its
/// first model (it must satisfy the hard clauses that do not involve rules:
/// the caller passes "every cell keeps its fused state").
///
/// # Errors
/// Those of [`solve_until`]; the timeout is no error.
pub fn solve(cnf: &WeightedCnf, fallback: &[bool], options: &SolveOptions) -> Result<Solution, SolveError> {
    solve_until(cnf, fallback, options, &Deadline::after(options.timeout))
}

/// [`solve`] with the deadline given (`options.timeout` is not read): a
/// pipeline that started the clock before grounding passes what is left.
///
/// # Errors
/// [`SolveError::Infeasible`] when no assignment satisfies the hard clauses (an empty hard clause included);
/// [`SolveError::Threads`] when the worker pool cannot be built; [`SolveError::Unsound`] (a bug). A deadline that
/// passes is no error: the best model found is returned, not proven optimal.
pub fn solve_until(
    cnf: &WeightedCnf,
    fallback: &[bool],
    options: &SolveOptions,
    deadline: &Deadline,
) -> Result<Solution, SolveError> {
    // An empty hard clause (`h 0` in a file) belongs to no variable, so no
    // component would carry it: it makes the whole problem infeasible here.
    if cnf.hard.iter().any(|c| c.is_empty()) {
        return Err(SolveError::Infeasible);
    }
    let deadline = *deadline;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|_| SolveError::Threads(options.threads))?;
    let mut model = fallback.to_vec();
    model.resize(cnf.n_vars as usize, false);
    let mut lower_bound = cnf.offset;
    let parts = components::partition(cnf.n_vars, cnf.hard.iter().as_slice(), &cnf.soft);
    let n_components = if options.decompose {
        let results: Vec<Result<Part, oll::Infeasible>> = pool.install(|| {
            (0..parts.len())
                .into_par_iter()
                .map(|k| solve_part(&parts, k, cnf, fallback, &deadline, options.backend))
                .collect()
        });
        for (k, r) in results.into_iter().enumerate() {
            lower_bound += r.map_err(|_| SolveError::Infeasible)?.write(parts.vars(k), &mut model);
        }
        parts.len()
    } else {
        // One OLL problem for everything that carries weight; the parts without
        // any keep their fused states as in a decomposed solve.
        let (kept, weighted): (Vec<usize>, Vec<usize>) =
            (0..parts.len()).partition(|&k| keeps_fallback(&parts, k, cnf, fallback));
        if !weighted.is_empty() {
            let hard = cnf.hard.iter().as_slice();
            let merged = components::merge(weighted.iter().map(|&k| parts.component(k, hard, &cnf.soft)).collect());
            let r = pool
                .install(|| solve_by_oll(&merged, &cnf.levels, &deadline, options.backend))
                .map_err(|_| SolveError::Infeasible)?;
            if let Some(m) = r.model {
                for (local, global) in merged.vars.iter().enumerate() {
                    model[*global as usize] = m[local];
                }
            }
            lower_bound += r.lower_bound;
        }
        kept.len() + 1
    };
    let cost = cnf.cost(&|l: rustsat::types::Lit| model[l.var().idx()] != l.is_neg());
    // A bound above a model's cost cannot be: the solver's bookkeeping is wrong.
    if lower_bound > cost {
        return Err(SolveError::Unsound { cost, lower_bound });
    }
    Ok(Solution { optimal: cost == lower_bound, model, cost, lower_bound, components: n_components })
}
