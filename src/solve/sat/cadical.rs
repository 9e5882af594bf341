//! CaDiCaL through the `cadical` crate.

use super::{Answer, SatSolver};
use crate::solve::Deadline;
use rustsat::encodings::CollectClauses;
use rustsat::types::{Clause, Lit};

/// Asks CaDiCaL to stop once the deadline has passed.
struct Stop(Deadline);

impl ::cadical::Callbacks for Stop {
    fn terminate(&mut self) -> bool {
        self.0.passed()
    }
}

/// A CaDiCaL instance.
pub struct Cadical {
    solver: ::cadical::Solver<Stop>,
    clauses: usize,
}

impl SatSolver for Cadical {
    fn new(n_vars: u32, deadline: Deadline) -> Self {
        let mut solver = ::cadical::Solver::<Stop>::new();
        // Every variable exists from the start, so values of unconstrained ones are defined.
        solver.reserve(n_vars as i32);
        if deadline.is_set() {
            solver.set_callbacks(Some(Stop(deadline)));
        }
        Cadical { solver, clauses: 0 }
    }

    fn add(&mut self, clause: &[Lit]) {
        self.clauses += 1;
        self.solver.add_clause(clause.iter().map(|l| l.to_ipasir()));
    }

    fn solve_under(&mut self, assumptions: &[Lit]) -> Answer {
        match self.solver.solve_with(assumptions.iter().map(|l| l.to_ipasir())) {
            Some(true) => Answer::Sat,
            Some(false) => Answer::Unsat,
            None => Answer::Interrupted,
        }
    }

    fn value(&self, lit: Lit) -> bool {
        if lit.var().idx32() as i32 >= self.solver.max_variable() {
            return lit.is_neg();
        }
        // `None`: the formula holds either way; read it as false like an unseen variable.
        self.solver.value(lit.to_ipasir()).unwrap_or(lit.is_neg())
    }

    fn failed(&mut self, assumptions: &[Lit]) -> Vec<Lit> {
        assumptions.iter().copied().filter(|l| self.solver.failed(l.to_ipasir())).collect()
    }
}

impl CollectClauses for Cadical {
    fn n_clauses(&self) -> usize {
        self.clauses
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
