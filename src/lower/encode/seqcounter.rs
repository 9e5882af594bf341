//! The sequential counter of Carsten Sinz, "Towards an Optimal CNF Encoding of
//! Boolean Cardinality Constraints", CP 2005 (LT_SEQ^{n,k}).
//!
//! rustsat 0.7 has no sequential counter, so it is written here. Register
//! `s[i][j]` (0-based i < n−1, j < k) means "at least j+1 of x_0..=x_i are true";
//! the clauses only force registers up, which is the half a reified
//! `cond → Σx ≤ k` needs: O(n·k) clauses and (n−1)·k auxiliary variables.

use super::card::{CardinalityEncoding, Sink};
use rustsat::types::Lit;

/// Sinz's sequential counter, reified and upward-only: (n−1)·k registers and O(n·k) clauses for at most k of n.
pub struct SequentialCounter;

impl CardinalityEncoding for SequentialCounter {
    fn at_most(&self, x: &[Lit], k: usize, cond: Lit, sink: &mut Sink<'_>) {
        let n = x.len();
        debug_assert!(k > 0 && k < n);
        // s[i] holds the k registers after reading x_0..=x_i, for i < n−1.
        let s: Vec<Vec<Lit>> = (0..n - 1).map(|_| (0..k).map(|_| sink.fresh()).collect()).collect();
        // x_0 → s[0][0]
        sink.clause(&[!x[0], s[0][0]]);
        for i in 1..n - 1 {
            // x_i → s[i][0];  s[i−1][j] → s[i][j]
            sink.clause(&[!x[i], s[i][0]]);
            for (prev, next) in s[i - 1].iter().zip(&s[i]) {
                sink.clause(&[!*prev, *next]);
            }
            // x_i ∧ s[i−1][j−1] → s[i][j]
            for j in 1..k {
                sink.clause(&[!x[i], !s[i - 1][j - 1], s[i][j]]);
            }
            // overflow: x_i ∧ s[i−1][k−1] → ¬cond
            sink.clause(&[!cond, !x[i], !s[i - 1][k - 1]]);
        }
        sink.clause(&[!cond, !x[n - 1], !s[n - 2][k - 1]]);
    }

    fn name(&self) -> &'static str {
        "sequential counter"
    }
}

#[cfg(test)]
mod tests {
    use super::super::card::{at_most, CardEncoding, Sink};
    use crate::solve::sat::{Answer, Backend, SatSolver};
    use crate::solve::Deadline;
    use rustsat::instances::{BasicVarManager, Cnf, ManageVars};
    use rustsat::types::Lit;

    /// Exhaustive truth tables: for every n ≤ 8, every bound 0 ≤ k ≤ n and every
    /// assignment of the inputs, the clauses are satisfiable with `cond` true
    /// exactly when at most k inputs are true, and always with `cond` false.
    fn exhaustive(enc: CardEncoding) {
        for backend in Backend::all() {
            crate::with_backend!(*backend, S => exhaustive_on::<S>(enc));
        }
    }

    fn exhaustive_on<S: SatSolver>(enc: CardEncoding) {
        for n in 1..=8usize {
            for k in 0..=n {
                let mut vars = BasicVarManager::default();
                let x: Vec<Lit> = (0..n).map(|_| vars.new_var().pos_lit()).collect();
                let cond = vars.new_var().pos_lit();
                let mut cnf = Cnf::new();
                at_most(enc.encoder(), &x, k, cond, &mut Sink { cnf: &mut cnf, vars: &mut vars });
                let mut solver = S::new(0, Deadline::NONE);
                for clause in cnf.iter() {
                    solver.add(&clause[..]);
                }
                for bits in 0u32..(1 << n) {
                    let mut assumps: Vec<Lit> =
                        x.iter().enumerate().map(|(i, l)| if bits >> i & 1 == 1 { *l } else { !*l }).collect();
                    assumps.push(cond);
                    let expect = bits.count_ones() as usize <= k;
                    let got = solver.solve_under(&assumps) == Answer::Sat;
                    assert_eq!(got, expect, "{} n={n} k={k} inputs={bits:b}", enc.encoder().name());
                    *assumps.last_mut().expect("cond") = !cond;
                    assert_eq!(solver.solve_under(&assumps), Answer::Sat);
                }
            }
        }
    }

    #[test]
    fn sequential_counter_truth_tables() {
        exhaustive(CardEncoding::SeqCounter);
    }

    #[test]
    fn totalizer_truth_tables() {
        exhaustive(CardEncoding::Totalizer);
    }

    #[test]
    fn sequential_counter_size_is_linear_in_n_times_k() {
        let mut vars = BasicVarManager::default();
        let x: Vec<Lit> = (0..10).map(|_| vars.new_var().pos_lit()).collect();
        let cond = vars.new_var().pos_lit();
        let before = vars.n_used();
        let mut cnf = Cnf::new();
        CardEncoding::SeqCounter.encoder().at_most(&x, 3, cond, &mut Sink { cnf: &mut cnf, vars: &mut vars });
        assert_eq!(vars.n_used() - before, 9 * 3);
        // 1 + per middle input (1 + k + (k−1) + 1) + 1 = 2 + 8·(2k+1)
        assert_eq!(cnf.len(), 2 + 8 * 7);
    }
}
