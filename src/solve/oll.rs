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
use crate::cnf::Levels;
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

/// Solves one component with the SAT back-end `S`, level by level when its
/// weights carry priority `levels` (see [`Levels`]): each level is solved by
/// OLL on its own weights, then fixed at its optimum before the next.
///
/// Fixing a level costs no search: when OLL has proven a level's optimum `c`,
/// every assignment's cost on that level is `c` plus the remaining weight of
/// the assumptions it falsifies (original softs and totalizer outputs alike).
/// So the assignments of cost `c` are exactly those satisfying every
/// assumption that still has weight, which become hard clauses.
///
/// # Errors
/// [`Infeasible`] when the hard clauses are unsatisfiable. A deadline that passes is no error: the best model found is
/// returned, or `model: None` when it came before the first one.
pub fn solve<S: SatSolver>(c: &Component, levels: &Levels, deadline: &Deadline) -> Result<Outcome, Infeasible> {
    let n = c.vars.len() as u32;
    let mut solver = S::new(n, *deadline);
    for clause in &c.hard {
        solver.add(clause);
    }
    let mut vars = BasicVarManager::from_next_free(Var::new(n));
    // A first model gives an upper bound and proves the hard clauses satisfiable.
    let mut best = match solver.solve_under(&[]) {
        Answer::Sat => model_of(&solver, n),
        Answer::Unsat => return Err(Infeasible),
        // Timed out before any model: every soft counts as falsified.
        Answer::Interrupted => return Ok(Outcome { model: None, cost: u64::MAX, lower_bound: 0 }),
    };
    let cost_of = |m: &[bool]| -> u64 { falsified(&c.soft, m).map(|(_, w)| w).sum() };
    let mut lower_bound = 0u64;
    for (i, level) in levels.iter().enumerate() {
        // The level's own weight of every soft literal, merged per literal.
        let mut weights: BTreeMap<Lit, u64> = BTreeMap::new();
        for (l, w) in &c.soft {
            let own = levels.own(*w, i);
            if own > 0 {
                *weights.entry(*l).or_insert(0) += own;
            }
        }
        let level_cost = |m: &[bool]| -> u64 { falsified(&c.soft, m).map(|(_, w)| levels.own(*w, i)).sum() };
        let mut oll = Oll { solver: &mut solver, vars: &mut vars, n, weights };
        let found = oll.minimize(&mut best, &cost_of, &level_cost, deadline)?;
        lower_bound += found.lower_bound * level.scale;
        if !found.proven {
            break;
        }
        if i + 1 < levels.len() {
            oll.harden();
        }
    }
    Ok(Outcome { cost: cost_of(&best), model: Some(best), lower_bound })
}

/// The soft literals `m` falsifies.
fn falsified<'a>(soft: &'a [(Lit, u64)], m: &'a [bool]) -> impl Iterator<Item = &'a (Lit, u64)> + 'a {
    soft.iter().filter(|(l, _)| m[l.var().idx()] == l.is_neg())
}

/// The values of the component's own variables in the solver's last model.
fn model_of<S: SatSolver>(s: &S, n: u32) -> Vec<bool> {
    (0..n).map(|v| s.value(Var::new(v).pos_lit())).collect()
}

/// The OLL state of one level on the component's solver.
struct Oll<'s, S> {
    solver: &'s mut S,
    vars: &'s mut BasicVarManager,
    /// The component's variables (the rest are totalizers').
    n: u32,
    /// Remaining weight of every assumption with weight left.
    weights: BTreeMap<Lit, u64>,
}

/// What one level's minimisation found.
struct LevelResult {
    /// The level's proven lower bound, from cores alone.
    lower_bound: u64,
    /// True when the best model's cost on the level equals that bound.
    proven: bool,
}

impl<S: SatSolver> Oll<'_, S> {
    /// Minimises the level's weight, keeping in `best` the model of least
    /// `cost_of` (the whole scaled objective: with every higher level fixed,
    /// it orders models by this level first).
    fn minimize(
        &mut self,
        best: &mut Vec<bool>,
        cost_of: &impl Fn(&[bool]) -> u64,
        level_cost: &impl Fn(&[bool]) -> u64,
        deadline: &Deadline,
    ) -> Result<LevelResult, Infeasible> {
        let mut ub = level_cost(best);
        let mut best_cost = cost_of(best);
        let mut lb = 0u64;
        let mut cards: Vec<Card> = Vec::new();
        // Which totalizer output an assumption is: (card, k) for "at most k violated". Kept for good.
        let mut output_of: BTreeMap<Lit, (usize, usize)> = BTreeMap::new();
        // Work waiting until the current assumptions are satisfiable (weight-aware
        // core extraction): new totalizers, and weight for outputs "at most k+1".
        let mut pending = Pending::default();
        let mut threshold = next_threshold(&self.weights, u64::MAX);
        // The assumptions of the next call: every literal with weight at least the threshold, in
        // literal order. Kept between calls (a core only removes literals) rather than gathered
        // from `weights` for each of the thousands of calls on a wall component.
        let mut assumps: Vec<Lit> = Vec::new();
        let mut stale = true;
        while lb < ub {
            // The terminator only interrupts the SAT search; encoding and
            // bookkeeping between calls are checked here.
            if deadline.passed() {
                return Ok(LevelResult { lower_bound: lb, proven: false });
            }
            if stale {
                assumps.clear();
                assumps.extend(self.weights.iter().filter(|(_, w)| **w >= threshold).map(|(l, _)| *l));
                stale = false;
            }
            match self.solver.solve_under(&assumps) {
                Answer::Sat => {
                    let m = model_of(self.solver, self.n);
                    let cost = cost_of(&m);
                    if cost < best_cost {
                        best_cost = cost;
                        ub = level_cost(&m);
                        *best = m;
                    }
                    if !pending.is_empty() {
                        self.encode(&mut pending, &mut cards, &mut output_of);
                        stale = true;
                        continue;
                    }
                    let lower = next_threshold(&self.weights, threshold);
                    if lower == 0 {
                        // Every assumption with weight left holds. By the OLL invariant the
                        // model's cost is the lower bound; if not, the result stays unproven.
                        break;
                    }
                    threshold = lower;
                    stale = true;
                }
                Answer::Unsat => {
                    let core = self.solver.failed(&assumps);
                    if core.is_empty() {
                        return Err(Infeasible);
                    }
                    let wmin = core.iter().map(|a| self.weights.get(a).copied().unwrap_or(0)).min().unwrap_or(0);
                    lb += wmin;
                    // The core's literals that fall below the threshold leave the assumptions.
                    let mut dropped: Vec<Lit> = Vec::new();
                    for a in &core {
                        if let Some(w) = self.weights.get_mut(a) {
                            *w -= wmin;
                            if *w < threshold {
                                dropped.push(*a);
                            }
                            if *w == 0 {
                                self.weights.remove(a);
                            }
                        }
                        // A violated "at most k" output asks for "at most k+1" (OLL), each time.
                        if let Some(&(idx, k)) = output_of.get(a) {
                            *pending.bumps.entry((idx, k + 1)).or_insert(0) += wmin;
                        }
                    }
                    dropped.sort_unstable();
                    assumps.retain(|l| dropped.binary_search(l).is_err());
                    if core.len() == 1 {
                        self.solver.add(&[!core[0]]);
                    } else {
                        pending.cores.push((core, wmin));
                    }
                }
                Answer::Interrupted => return Ok(LevelResult { lower_bound: lb, proven: false }),
            }
        }
        let proven = lb == ub;
        if proven {
            // The bound may meet the model with work pending: its weight belongs
            // to the level's remaining assumptions before they are fixed.
            self.encode(&mut pending, &mut cards, &mut output_of);
        }
        Ok(LevelResult { lower_bound: lb, proven })
    }

    /// Encodes the pending totalizers and output bumps, giving their outputs weight.
    fn encode(&mut self, pending: &mut Pending, cards: &mut Vec<Card>, output_of: &mut BTreeMap<Lit, (usize, usize)>) {
        for (core, w) in pending.cores.drain(..) {
            let idx = cards.len();
            cards.push(Card { tot: core.iter().map(|a| !*a).collect(), outputs: BTreeMap::new() });
            pending.bumps.insert((idx, 1), w);
        }
        for ((idx, k), w) in std::mem::take(&mut pending.bumps) {
            let card = &mut cards[idx];
            let out = match card.outputs.get(&k) {
                Some(out) => Some(*out),
                None => encode_bound(&mut card.tot, k, self.solver, self.vars),
            };
            // None: "at most k" holds trivially (k ≥ the core's size), nothing to pay.
            if let Some(out) = out {
                card.outputs.insert(k, out);
                output_of.insert(out, (idx, k));
                *self.weights.entry(out).or_insert(0) += w;
            }
        }
    }

    /// Fixes the level at its proven optimum: every assumption with weight left becomes a hard unit.
    fn harden(self) {
        for l in self.weights.keys() {
            self.solver.add(&[*l]);
        }
    }
}

/// Work that waits until the current assumptions are satisfiable.
#[derive(Default)]
struct Pending {
    /// New cores, each with its least weight.
    cores: Vec<(Vec<Lit>, u64)>,
    /// Weight for outputs "at most k" of a totalizer, by (card, k).
    bumps: BTreeMap<(usize, usize), u64>,
}

impl Pending {
    fn is_empty(&self) -> bool {
        self.cores.is_empty() && self.bumps.is_empty()
    }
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
