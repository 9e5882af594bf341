//! OLL: core-guided MaxSAT with soft cardinality constraints.
//!
//! A. Morgado, C. Dodaro, J. Marques-Silva, "Core-Guided MaxSAT with Soft
//! Cardinality Constraints", CP 2014 (after B. Andres, B. Kaufmann, O. Matheis,
//! T. Schaub, "Unsatisfiability-based optimization in clasp", ICLP 2012).
//! With weight stratification (J. Marques-Silva, J. Argelich, A. Graça,
//! I. Lynce, "Boolean lexicographic optimization", 2011; diversity-based
//! levels as in RC2, A. Ignatiev, A. Morgado, J. Marques-Silva, JSAT 2019)
//! and weight-aware core extraction (J. Berg, M. Järvisalo, "Weight-Aware Core
//! Extraction in SAT-Based MaxSAT Solving", CP 2017): new cardinality
//! constraints wait until the current assumptions are satisfiable.
//!
//! Each soft literal is an assumption; a core (a set of assumptions that
//! cannot hold together) raises the lower bound by its least weight and is
//! replaced by a totalizer over its violations, whose outputs "at most k
//! violated" become new soft literals. When the assumptions of all
//! remaining weight are satisfiable, the model's cost equals the lower bound:
//! it is optimal.

use super::components::Component;
use super::Deadline;
use rustsat::encodings::card::{BoundUpper, BoundUpperIncremental, Totalizer};
use rustsat::instances::BasicVarManager;
use rustsat::solvers::{ControlSignal, Solve, SolveIncremental, SolverResult, Terminate};
use rustsat::types::{Lit, TernaryVal, Var};
use rustsat_cadical::CaDiCaL;
use std::collections::BTreeMap;

/// The result on one component.
pub struct Outcome {
    /// The best assignment found, per local variable; `None` when the deadline
    /// came before the first model.
    pub model: Option<Vec<bool>>,
    /// Its cost (an upper bound on the optimum).
    pub cost: u64,
    /// A proven lower bound on the optimum.
    pub lower_bound: u64,
}

/// The hard clauses are unsatisfiable.
pub struct Infeasible;

/// A soft cardinality constraint: "at most `bound` of the totalizer's inputs hold".
struct Card {
    tot: Totalizer,
    bound: usize,
    weight: u64,
}

pub fn solve(c: &Component, deadline: &Deadline) -> Result<Outcome, Infeasible> {
    let n = c.vars.len() as u32;
    let mut solver = CaDiCaL::default();
    let deadline_at = deadline.clone();
    solver.attach_terminator(
        move || {
            if deadline_at.passed() {
                ControlSignal::Terminate
            } else {
                ControlSignal::Continue
            }
        },
    );
    for clause in &c.hard {
        // Adding clauses only fails when memory runs out.
        solver.add_clause(clause.iter().copied().collect()).map_err(|_| Infeasible)?;
    }
    let mut vars = BasicVarManager::from_next_free(Var::new(n));
    let model_of = |s: &CaDiCaL| -> Vec<bool> {
        (0..n).map(|v| s.var_val(Var::new(v)).map(|t| t == TernaryVal::True).unwrap_or(false)).collect()
    };
    let cost_of =
        |m: &[bool]| -> u64 { c.soft.iter().filter(|(l, _)| m[l.var().idx()] == l.is_neg()).map(|(_, w)| w).sum() };

    // A first model gives an upper bound and proves the hard clauses satisfiable.
    let mut best = match solver.solve() {
        Ok(SolverResult::Sat) => model_of(&solver),
        Ok(SolverResult::Unsat) => return Err(Infeasible),
        _ => {
            // Timed out before any model: every soft counts as falsified.
            return Ok(Outcome { model: None, cost: u64::MAX, lower_bound: 0 });
        }
    };
    let mut ub = cost_of(&best);
    let mut lb = 0u64;

    // Remaining weight of every assumption; merged when a literal is soft twice.
    let mut weights: BTreeMap<Lit, u64> = BTreeMap::new();
    for (l, w) in &c.soft {
        *weights.entry(*l).or_insert(0) += w;
    }
    let mut cards: Vec<Card> = Vec::new();
    let mut card_of: BTreeMap<Lit, usize> = BTreeMap::new();
    // Cores waiting for their cardinality constraints (weight-aware core extraction).
    let mut pending_cores: Vec<(Vec<Lit>, u64)> = Vec::new();
    let mut pending_bumps: Vec<(usize, u64)> = Vec::new();
    let mut threshold = next_threshold(&weights, u64::MAX);

    while lb < ub {
        // The terminator only interrupts CaDiCaL's search; encoding and
        // bookkeeping between calls are checked here.
        if deadline.passed() {
            break;
        }
        let assumps: Vec<Lit> = weights.iter().filter(|(_, w)| **w >= threshold).map(|(l, _)| *l).collect();
        match solver.solve_assumps(&assumps) {
            Ok(SolverResult::Sat) => {
                let m = model_of(&solver);
                let cost = cost_of(&m);
                if cost < ub {
                    ub = cost;
                    best = m;
                }
                if !pending_cores.is_empty() || !pending_bumps.is_empty() {
                    for (core, w) in pending_cores.drain(..) {
                        let mut tot: Totalizer = core.iter().map(|a| !*a).collect();
                        let Some(out) = encode_bound(&mut tot, 1, &mut solver, &mut vars) else {
                            continue;
                        };
                        card_of.insert(out, cards.len());
                        *weights.entry(out).or_insert(0) += w;
                        cards.push(Card { tot, bound: 1, weight: w });
                    }
                    for (idx, w) in pending_bumps.drain(..) {
                        let card = &mut cards[idx];
                        card.bound += 1;
                        card.weight = w;
                        if let Some(out) = encode_bound(&mut card.tot, card.bound, &mut solver, &mut vars) {
                            card_of.insert(out, idx);
                            *weights.entry(out).or_insert(0) += w;
                        }
                    }
                    continue;
                }
                let lower = next_threshold(&weights, threshold);
                if lower == 0 {
                    // Every assumption with weight left holds: this model's cost is the lower bound.
                    lb = ub.min(lb.max(cost));
                    break;
                }
                threshold = lower;
            }
            Ok(SolverResult::Unsat) => {
                let core: Vec<Lit> = match solver.core() {
                    Ok(core) => core.into_iter().map(|l| !l).collect(),
                    Err(_) => break,
                };
                if core.is_empty() {
                    return Err(Infeasible);
                }
                let wmin = core.iter().map(|a| weights.get(a).copied().unwrap_or(0)).min().unwrap_or(0);
                lb += wmin;
                for a in &core {
                    if let Some(w) = weights.get_mut(a) {
                        *w -= wmin;
                        if *w == 0 {
                            weights.remove(a);
                        }
                    }
                    // A violated "at most k" output asks for "at most k+1" (OLL).
                    if let Some(idx) = card_of.remove(a) {
                        pending_bumps.push((idx, wmin));
                    }
                }
                if core.len() == 1 {
                    let _ = solver.add_clause([!core[0]].into_iter().collect());
                } else {
                    pending_cores.push((core, wmin));
                }
            }
            _ => break, // interrupted by the deadline
        }
    }
    Ok(Outcome { model: Some(best), cost: ub, lower_bound: lb.min(ub) })
}

/// Encodes "at most `bound`" on the totalizer and returns its assumption
/// literal, or `None` when the bound is trivially true.
fn encode_bound(tot: &mut Totalizer, bound: usize, solver: &mut CaDiCaL, vars: &mut BasicVarManager) -> Option<Lit> {
    if tot.encode_ub_change(bound..=bound, solver, vars).is_err() {
        return None;
    }
    match tot.enforce_ub(bound) {
        Ok(units) => units.first().copied(),
        Err(_) => None,
    }
}

/// The next stratification level: the largest remaining weight below `above`
/// (0 when there is none). Solving the heavy softs first finds their cores
/// before the many light ones dilute the search.
fn next_threshold(weights: &BTreeMap<Lit, u64>, above: u64) -> u64 {
    weights.values().copied().filter(|w| *w < above).max().unwrap_or(0)
}
