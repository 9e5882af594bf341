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
//! cannot hold together) raises the lower bound by its least weight `w` and is
//! replaced by a totalizer over its violations, whose output "at most 1
//! violated" becomes a new soft literal of weight `w`. Whenever an output "at
//! most k" of a totalizer is itself in a core of least weight `w`, the output
//! "at most k+1" of the same totalizer gains weight `w` — every time, also
//! when "at most k" keeps weight and shows up in later cores (losing that
//! weight made the bound, and so the model, too weak: the wrong optima of
//! issues 23, 24 and 26). When the assumptions of all remaining weight are
//! satisfiable, the model's cost equals the lower bound: it is optimal. The
//! lower bound comes from cores alone, never from a model's cost.

use super::components::Component;
use super::sat::{Answer, SatSolver};
use super::Deadline;
use rustsat::encodings::card::{BoundUpper, BoundUpperIncremental, Totalizer};
use rustsat::instances::BasicVarManager;
use rustsat::types::{Lit, Var};
use std::collections::BTreeMap;

/// The result on one component.
pub struct Outcome {
    /// The best assignment found, per local variable; `None` when the deadline
    /// came before the first model.
    pub model: Option<Vec<bool>>,
    /// Its cost (an upper bound on the optimum).
    pub cost: u64,
    /// A proven lower bound on the optimum, from cores alone.
    pub lower_bound: u64,
}

/// The hard clauses are unsatisfiable.
pub struct Infeasible;

/// A totalizer over the violations of one core, with the outputs encoded so far.
struct Card {
    tot: Totalizer,
    /// Assumption literal of "at most k violated", per k encoded.
    outputs: BTreeMap<usize, Lit>,
}

/// Solves one component with the SAT back-end `S`.
///
/// # Errors
/// [`Infeasible`] when the hard clauses are unsatisfiable. A deadline that passes is no error: the best model found is
/// returned, or `model: None` when it came before the first one.
pub fn solve<S: SatSolver>(c: &Component, deadline: &Deadline) -> Result<Outcome, Infeasible> {
    let n = c.vars.len() as u32;
    let mut solver = S::new(n, *deadline);
    for clause in &c.hard {
        solver.add(clause);
    }
    let mut vars = BasicVarManager::from_next_free(Var::new(n));
    let model_of = |s: &S| -> Vec<bool> { (0..n).map(|v| s.value(Var::new(v).pos_lit())).collect() };
    let cost_of =
        |m: &[bool]| -> u64 { c.soft.iter().filter(|(l, _)| m[l.var().idx()] == l.is_neg()).map(|(_, w)| w).sum() };

    // A first model gives an upper bound and proves the hard clauses satisfiable.
    let mut best = match solver.solve_under(&[]) {
        Answer::Sat => model_of(&solver),
        Answer::Unsat => return Err(Infeasible),
        // Timed out before any model: every soft counts as falsified.
        Answer::Interrupted => return Ok(Outcome { model: None, cost: u64::MAX, lower_bound: 0 }),
    };
    let mut ub = cost_of(&best);
    let mut lb = 0u64;

    // Remaining weight of every assumption; merged when a literal is soft twice.
    let mut weights: BTreeMap<Lit, u64> = BTreeMap::new();
    for (l, w) in &c.soft {
        *weights.entry(*l).or_insert(0) += w;
    }
    let mut cards: Vec<Card> = Vec::new();
    // Which totalizer output an assumption is: (card, k) for "at most k violated". Kept for good.
    let mut output_of: BTreeMap<Lit, (usize, usize)> = BTreeMap::new();
    // Work waiting until the current assumptions are satisfiable (weight-aware
    // core extraction): new totalizers, and weight for outputs "at most k+1".
    let mut pending_cores: Vec<(Vec<Lit>, u64)> = Vec::new();
    let mut pending_bumps: BTreeMap<(usize, usize), u64> = BTreeMap::new();
    let mut threshold = next_threshold(&weights, u64::MAX);

    while lb < ub {
        // The terminator only interrupts the SAT search; encoding and
        // bookkeeping between calls are checked here.
        if deadline.passed() {
            break;
        }
        let assumps: Vec<Lit> = weights.iter().filter(|(_, w)| **w >= threshold).map(|(l, _)| *l).collect();
        match solver.solve_under(&assumps) {
            Answer::Sat => {
                let m = model_of(&solver);
                let cost = cost_of(&m);
                if cost < ub {
                    ub = cost;
                    best = m;
                }
                if !pending_cores.is_empty() || !pending_bumps.is_empty() {
                    for (core, w) in pending_cores.drain(..) {
                        let idx = cards.len();
                        cards.push(Card { tot: core.iter().map(|a| !*a).collect(), outputs: BTreeMap::new() });
                        pending_bumps.insert((idx, 1), w);
                    }
                    for ((idx, k), w) in std::mem::take(&mut pending_bumps) {
                        let card = &mut cards[idx];
                        let out = match card.outputs.get(&k) {
                            Some(out) => Some(*out),
                            None => encode_bound(&mut card.tot, k, &mut solver, &mut vars),
                        };
                        // None: "at most k" holds trivially (k ≥ the core's size), nothing to pay.
                        if let Some(out) = out {
                            card.outputs.insert(k, out);
                            output_of.insert(out, (idx, k));
                            *weights.entry(out).or_insert(0) += w;
                        }
                    }
                    continue;
                }
                let lower = next_threshold(&weights, threshold);
                if lower == 0 {
                    // Every assumption with weight left holds. By the OLL invariant the
                    // model's cost is the lower bound; if not, the result stays unproven.
                    break;
                }
                threshold = lower;
            }
            Answer::Unsat => {
                let core = solver.failed(&assumps);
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
                    // A violated "at most k" output asks for "at most k+1" (OLL), each time.
                    if let Some(&(idx, k)) = output_of.get(a) {
                        *pending_bumps.entry((idx, k + 1)).or_insert(0) += wmin;
                    }
                }
                if core.len() == 1 {
                    solver.add(&[!core[0]]);
                } else {
                    pending_cores.push((core, wmin));
                }
            }
            Answer::Interrupted => break,
        }
    }
    Ok(Outcome { model: Some(best), cost: ub, lower_bound: lb })
}

/// Encodes "at most `bound`" on the totalizer and returns its assumption
/// literal, or `None` when the bound is trivially true.
fn encode_bound<S: SatSolver>(
    tot: &mut Totalizer,
    bound: usize,
    solver: &mut S,
    vars: &mut BasicVarManager,
) -> Option<Lit> {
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
