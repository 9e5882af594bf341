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
    solve_in_groups::<S>(c, levels, deadline, GROUP)
}

/// Soft literals in a group of a stratum's first calls, in the component's order (instance
/// order: the rules of neighbouring cells). Measured on the Intel map: 256 passes 27 % fewer
/// assumptions than no groups (64 more calls' models cost more than they save; 1024 leaves the
/// components of a few hundred literals ungrouped); docs/BENCHMARKS.md, "Where the time goes".
pub const GROUP: usize = 256;

/// [`solve`] with groups of `group` soft literals (every size gives the optimum; tests use tiny ones).
///
/// # Errors
/// Those of [`solve`].
pub fn solve_in_groups<S: SatSolver>(
    c: &Component,
    levels: &Levels,
    deadline: &Deadline,
    group: usize,
) -> Result<Outcome, Infeasible> {
    let group = group.max(1);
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
        let found = oll.minimize(Search::new(&mut best, &cost_of, &level_cost, deadline), &c.soft, group)?;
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
    /// Minimises the level's weight, keeping in the search's best model the one of least
    /// `cost_of` (the whole scaled objective: with every higher level fixed, it orders models by
    /// this level first).
    ///
    /// A stratum with more than two groups of `group` soft literals is first searched group by
    /// group, then on all its assumptions: see [`Search::until_sat`].
    fn minimize(
        &mut self,
        mut search: Search<'_>,
        soft: &[(Lit, u64)],
        group: usize,
    ) -> Result<LevelResult, Infeasible> {
        let mut threshold = next_threshold(&self.weights, u64::MAX);
        'strata: while search.lb < search.ub && threshold > 0 {
            if self.weights.values().filter(|w| **w >= threshold).count() > 2 * group {
                for chunk in soft.chunks(group) {
                    let mut scope: Vec<Lit> = chunk.iter().map(|(l, _)| *l).collect();
                    scope.sort_unstable();
                    scope.dedup();
                    match search.until_sat(self, Some(scope), threshold)? {
                        Stop::Satisfied => {}
                        Stop::Bound => break 'strata,
                        Stop::Deadline => return Ok(LevelResult { lower_bound: search.lb, proven: false }),
                    }
                }
            }
            match search.until_sat(self, None, threshold)? {
                Stop::Satisfied => threshold = next_threshold(&self.weights, threshold),
                Stop::Bound => break,
                Stop::Deadline => return Ok(LevelResult { lower_bound: search.lb, proven: false }),
            }
        }
        // Every assumption with weight left holds (threshold 0), or the bound met the model. By the
        // OLL invariant the model's cost is then the lower bound; if not, the result stays unproven.
        let proven = search.lb == search.ub;
        if proven {
            // The bound may meet the model with work pending: its weight belongs
            // to the level's remaining assumptions before they are fixed.
            self.encode(&mut search.pending, &mut search.cards, &mut search.output_of);
        }
        Ok(LevelResult { lower_bound: search.lb, proven })
    }

    /// Encodes the pending totalizers and output bumps, giving their outputs weight.
    /// Returns the outputs that gained weight.
    fn encode(
        &mut self,
        pending: &mut Pending,
        cards: &mut Vec<Card>,
        output_of: &mut BTreeMap<Lit, (usize, usize)>,
    ) -> Vec<Lit> {
        let mut weighted = Vec::new();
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
                weighted.push(out);
            }
        }
        weighted
    }

    /// Fixes the level at its proven optimum: every assumption with weight left becomes a hard unit.
    fn harden(self) {
        for l in self.weights.keys() {
            self.solver.add(&[*l]);
        }
    }
}

/// How a run of SAT calls on one set of assumptions ended.
enum Stop {
    /// The assumptions with weight left hold, and nothing is pending.
    Satisfied,
    /// The lower bound met the best model's cost.
    Bound,
    /// The deadline passed.
    Deadline,
}

/// One level's search, carried across strata and groups.
struct Search<'a> {
    /// The model of least `cost_of` found so far (on every level).
    best: &'a mut Vec<bool>,
    /// The level's cost of the best model.
    ub: u64,
    /// The whole objective's cost of the best model.
    best_cost: u64,
    /// The level's lower bound, from cores alone.
    lb: u64,
    cards: Vec<Card>,
    /// Which totalizer output an assumption is: (card, k) for "at most k violated". Kept for good.
    output_of: BTreeMap<Lit, (usize, usize)>,
    /// Work waiting until the current assumptions are satisfiable (weight-aware
    /// core extraction): new totalizers, and weight for outputs "at most k+1".
    pending: Pending,
    /// A model's cost on the whole scaled objective, and on this level alone.
    cost_of: &'a dyn Fn(&[bool]) -> u64,
    level_cost: &'a dyn Fn(&[bool]) -> u64,
    deadline: &'a Deadline,
}

impl<'a> Search<'a> {
    /// The search of a level that starts from `best`.
    fn new(
        best: &'a mut Vec<bool>,
        cost_of: &'a dyn Fn(&[bool]) -> u64,
        level_cost: &'a dyn Fn(&[bool]) -> u64,
        deadline: &'a Deadline,
    ) -> Self {
        let (ub, best_cost) = (level_cost(best), cost_of(best));
        let (cards, output_of, pending) = (Vec::new(), BTreeMap::new(), Pending::default());
        Search { best, ub, best_cost, lb: 0, cards, output_of, pending, cost_of, level_cost, deadline }
    }

    /// Calls the solver until the assumptions with weight at least `threshold` hold with nothing
    /// pending, or the bound meets the best model.
    ///
    /// With a `scope` (a group of neighbouring soft literals, sorted), only its literals are
    /// assumed, and the outputs of the totalizers built meanwhile join it. A core under some of
    /// the assumptions is a core under all of them, so OLL's reformulation stays exact; the point
    /// is speed. A call costs the solver time for every assumption passed (CaDiCaL sorts them,
    /// and each is asked whether it failed), a wall component has hundreds to thousands of them,
    /// and its cores join neighbours: groups find most cores passing a few hundred assumptions
    /// each, and the calls on all of them afterwards find the cores across groups and prove the
    /// stratum.
    fn until_sat<S: SatSolver>(
        &mut self,
        oll: &mut Oll<'_, S>,
        mut scope: Option<Vec<Lit>>,
        threshold: u64,
    ) -> Result<Stop, Infeasible> {
        // The assumptions of the next call, in literal order. Kept between calls (a core only
        // removes literals) rather than gathered from `weights` for each of the thousands of
        // calls on a wall component.
        let mut assumps: Vec<Lit> = Vec::new();
        let mut stale = true;
        loop {
            if self.lb >= self.ub {
                return Ok(Stop::Bound);
            }
            // The terminator only interrupts the SAT search; encoding and
            // bookkeeping between calls are checked here.
            if self.deadline.passed() {
                return Ok(Stop::Deadline);
            }
            if stale {
                assumps.clear();
                match &scope {
                    Some(scope) => assumps
                        .extend(scope.iter().copied().filter(|l| oll.weights.get(l).is_some_and(|w| *w >= threshold))),
                    None => assumps.extend(oll.weights.iter().filter(|(_, w)| **w >= threshold).map(|(l, _)| *l)),
                }
                stale = false;
                if assumps.is_empty() && self.pending.is_empty() && scope.is_some() {
                    return Ok(Stop::Satisfied);
                }
            }
            match oll.solver.solve_under(&assumps) {
                Answer::Sat => {
                    let m = model_of(oll.solver, oll.n);
                    let cost = (self.cost_of)(&m);
                    if cost < self.best_cost {
                        self.best_cost = cost;
                        self.ub = (self.level_cost)(&m);
                        *self.best = m;
                    }
                    if self.pending.is_empty() {
                        return Ok(Stop::Satisfied);
                    }
                    let outputs = oll.encode(&mut self.pending, &mut self.cards, &mut self.output_of);
                    if let Some(scope) = &mut scope {
                        scope.extend(outputs);
                        scope.sort_unstable();
                        scope.dedup();
                    }
                    stale = true;
                }
                Answer::Unsat => {
                    let core = oll.solver.failed(&assumps);
                    if core.is_empty() {
                        return Err(Infeasible);
                    }
                    let wmin = core.iter().map(|a| oll.weights.get(a).copied().unwrap_or(0)).min().unwrap_or(0);
                    self.lb += wmin;
                    // The core's literals that fall below the threshold leave the assumptions.
                    let mut dropped: Vec<Lit> = Vec::new();
                    for a in &core {
                        if let Some(w) = oll.weights.get_mut(a) {
                            *w -= wmin;
                            if *w < threshold {
                                dropped.push(*a);
                            }
                            if *w == 0 {
                                oll.weights.remove(a);
                            }
                        }
                        // A violated "at most k" output asks for "at most k+1" (OLL), each time.
                        if let Some(&(idx, k)) = self.output_of.get(a) {
                            *self.pending.bumps.entry((idx, k + 1)).or_insert(0) += wmin;
                        }
                    }
                    dropped.sort_unstable();
                    assumps.retain(|l| dropped.binary_search(l).is_err());
                    if core.len() == 1 {
                        oll.solver.add(&[!core[0]]);
                    } else {
                        self.pending.cores.push((core, wmin));
                    }
                }
                Answer::Interrupted => return Ok(Stop::Deadline),
            }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::rng::Rng;
    use crate::solve::sat::Cadical;

    /// A random component over `n` variables: short hard clauses and weighted soft literals,
    /// with two priority levels when `levels` (weights scaled as the lowering scales them).
    fn component(rng: &mut Rng, n: u32, two_levels: bool) -> (Component, Levels) {
        let lit = |rng: &mut Rng| Lit::new(rng.range(0, u64::from(n) - 1) as u32, rng.chance(0.5));
        let hard =
            (0..rng.range(0, u64::from(n) + 4)).map(|_| (0..rng.range(1, 3)).map(|_| lit(rng)).collect()).collect();
        let softs: Vec<(Lit, u64, i64)> = (0..rng.range(3, 70))
            .map(|_| (lit(rng), [1, 1, 2, 5, 10][rng.range(0, 4) as usize], i64::from(two_levels && rng.chance(0.3))))
            .collect();
        let total = |p: i64| softs.iter().filter(|s| s.2 == p).map(|s| s.1).sum::<u64>();
        let levels = if two_levels {
            Levels::of(vec![(0, total(0)), (1, total(1))], u64::MAX / 2).expect("small weights")
        } else {
            Levels::default()
        };
        let soft = softs.iter().map(|&(l, w, p)| (l, w * levels.scale_of(p))).collect();
        (Component { vars: (0..n).collect(), hard, soft }, levels)
    }

    /// The optimum by enumeration, `None` when the hard clauses are unsatisfiable.
    fn brute_force(c: &Component, n: u32) -> Option<u64> {
        let holds = |m: u64, l: &Lit| ((m >> l.var().idx()) & 1 == 1) != l.is_neg();
        (0..1u64 << n)
            .filter(|&m| c.hard.iter().all(|cl| cl.iter().any(|l| holds(m, l))))
            .map(|m| c.soft.iter().filter(|(l, _)| !holds(m, l)).map(|(_, w)| w).sum())
            .min()
    }

    #[test]
    fn every_group_size_finds_the_optimum_enumeration_finds() {
        let mut rng = Rng::new(18);
        let mut grouped = 0;
        for round in 0..300 {
            let n = rng.range(4, 12) as u32;
            let (c, levels) = component(&mut rng, n, round % 3 == 0);
            let expected = brute_force(&c, n);
            for group in [1, 2, 3, 7, GROUP] {
                let got = solve_in_groups::<Cadical>(&c, &levels, &Deadline::NONE, group);
                match (expected, got) {
                    (None, Err(Infeasible)) => {}
                    (Some(opt), Ok(out)) => {
                        let m = out.model.expect("a model");
                        assert!(c.hard.iter().all(|cl| cl.iter().any(|l| m[l.var().idx()] != l.is_neg())));
                        let cost: u64 = falsified(&c.soft, &m).map(|(_, w)| w).sum();
                        assert_eq!((out.cost, out.lower_bound, cost), (opt, opt, opt), "round {round}, group {group}");
                    }
                    (e, g) => panic!("round {round}, group {group}: enumeration {e:?}, OLL {:?}", g.is_ok()),
                }
            }
            grouped += usize::from(c.soft.len() > 2 * 3);
        }
        // Most components are large enough for groups of 3 to be tried first.
        assert!(grouped > 200, "{grouped}");
    }
}
