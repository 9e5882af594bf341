//! BatSat (pure Rust) through `rustsat-batsat`.

use super::{Answer, SatSolver};
use crate::solve::Deadline;
use rustsat::encodings::CollectClauses;
use rustsat::solvers::{Solve, SolveIncremental, SolverResult};
use rustsat::types::{Clause, Lit, TernaryVal, Var};

/// Asks BatSat to stop once the deadline has passed.
#[derive(Default)]
pub struct Stop(Option<Deadline>);

impl ::batsat::Callbacks for Stop {
    fn stop(&self) -> bool {
        self.0.as_ref().is_some_and(Deadline::passed)
    }
}

/// A BatSat instance.
pub struct Batsat {
    solver: rustsat_batsat::Solver<Stop>,
}

impl SatSolver for Batsat {
    fn new(n_vars: u32, deadline: Deadline) -> Self {
        let mut solver = rustsat_batsat::Solver::<Stop>::default();
        solver.batsat_mut().cb_mut().0 = Some(deadline);
        if n_vars > 0 {
            // Reserving only fails when memory runs out, which ends the process anyway.
            let _ = solver.reserve(Var::new(n_vars - 1));
        }
        Batsat { solver }
    }

    fn add(&mut self, clause: &[Lit]) {
        // Adding a clause only fails when memory runs out.
        let _ = Solve::add_clause(&mut self.solver, clause.iter().copied().collect());
    }

    fn solve_under(&mut self, assumptions: &[Lit]) -> Answer {
        match self.solver.solve_assumps(assumptions) {
            Ok(SolverResult::Sat) => Answer::Sat,
            Ok(SolverResult::Unsat) => Answer::Unsat,
            _ => Answer::Interrupted,
        }
    }

    fn value(&self, lit: Lit) -> bool {
        matches!(self.solver.lit_val(lit), Ok(TernaryVal::True))
    }

    fn failed(&mut self, _assumptions: &[Lit]) -> Vec<Lit> {
        // rustsat reports a core as the negations of the failed assumptions.
        self.solver.core().map(|core| core.into_iter().map(|l| !l).collect()).unwrap_or_default()
    }
}

impl CollectClauses for Batsat {
    fn n_clauses(&self) -> usize {
        self.solver.n_clauses()
    }

    fn extend_clauses<T>(&mut self, clauses: T) -> Result<(), rustsat::OutOfMemory>
    where
        T: IntoIterator<Item = Clause>,
    {
        for clause in clauses {
            self.add(&clause[..]);
        }
        Ok(())
    }
}
