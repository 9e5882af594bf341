//! The whole job on one map: ground → lower → solve → derived map, with the
//! figures a user asks for (weights kept and given up per rule, sizes, seconds).

use crate::cnf::{Levels, WeightedCnf};
use crate::explain::reasons::Reasoner;
use crate::ground::cells::CellVars;
use crate::ground::estimate::{human_bytes, map_bytes};
use crate::ground::{ground_with_evidence, Budget, GroundError, Grounding};
use crate::ir::{Program, RuleWeight};
use crate::lower::encode::card::CardEncoding;
use crate::lower::lower;
use crate::map::evidence::Evidence;
use crate::map::{CategoricalMap, State};
use crate::solve::{solve_until, Deadline, SolveError, SolveOptions};
use rustsat::types::Lit;
use std::sync::Arc;
use std::time::Instant;

/// How [`derive()`] and [`run`] work: solver settings, cardinality encoding, memory limit and result check.
#[derive(Clone, Debug, Default)]
pub struct DeriveOptions {
    /// Threads, timeout, decomposition and SAT back-end; here `timeout` covers the whole job, grounding included.
    pub solve: SolveOptions,
    /// How counts are encoded in CNF: sequential counter (default) or totalizer.
    pub encoding: CardEncoding,
    /// Stop jobs that would need more than this many bytes ([`check_size`], then
    /// accounting while grounding); `None`: no limit.
    pub memory_limit: Option<u64>,
    /// How the result is checked before it is reported.
    pub certify: Certify,
    /// The fused masses that `mass(...)` tests read, when the map came as a mass map
    /// (`None`: all of a cell's mass is on its fused state).
    pub evidence: Option<Arc<Evidence>>,
}

/// The check every derivation passes before it is reported: the falsified
/// weight recomputed without the CNF must equal the solver's cost when it is
/// proven optimal, and the lower bound may never exceed it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Certify {
    /// Recompute from the ground formulas evaluated on the model (milliseconds).
    #[default]
    Formulas,
    /// Also judge every rule at every cell of the derived map straight from the
    /// checked program, independently of grounding (seconds on large maps with
    /// long windows: about as long as grounding at wall_len 23, ten times longer at 143).
    Rules,
}

/// What the rules did to one map.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The fused map with every uncertain cell set to its assumed state; fixed cells are unchanged and no new ∅ appears.
    pub derived: CategoricalMap,
    /// True when the falsified weight is proven minimal.
    pub optimal: bool,
    /// Total weight of the soft instances whose body holds on `derived` (hard instances weigh 0),
    /// each scaled by its priority level (SEMANTICS §3.5).
    pub satisfied_weight: u64,
    /// Total weight of the soft instances whose body is false on `derived`, the offset included (SEMANTICS §3.4),
    /// each scaled by its priority level.
    pub falsified_weight: u64,
    /// Proven lower bound on the falsified weight.
    pub lower_bound: u64,
    /// The falsified weight and lower bound per priority level, highest first, in the rules' own weights
    /// (one level, 0, for a program without `@`).
    pub levels: Vec<LevelOutcome>,
    /// One entry per rule, in the program's order.
    pub per_rule: Vec<RuleOutcome>,
    /// Problem sizes and seconds per stage.
    pub stats: Stats,
}

/// One priority level's share of the result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct LevelOutcome {
    /// The level (`@ LEVEL`).
    pub priority: i64,
    /// Weight of the level's falsified instances, as written in its rules.
    pub falsified_weight: u64,
    /// Proven lower bound on it, given that every higher level is at its optimum.
    pub lower_bound: u64,
}

/// One rule's share of the result.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RuleOutcome {
    /// The rule's name.
    pub rule: String,
    /// Cells at which the rule has an instance (scope and guard hold on the fused map).
    pub instances: usize,
    /// Instances whose body holds on the derived map.
    pub satisfied: usize,
    /// Instances whose body is false on the derived map, those folded to `false` included.
    pub falsified: usize,
    /// `falsified` times the rule's weight; 0 for a hard rule.
    pub falsified_weight: u64,
    /// Instances dropped because their scaled weight is below 1 (not in `instances`).
    #[serde(skip_serializing_if = "is_zero")]
    pub dropped: usize,
}

/// For `skip_serializing_if`: a number that is 0 (its type's default).
pub(crate) fn is_zero<T: Default + PartialEq>(n: &T) -> bool {
    *n == T::default()
}

/// Sizes of one job and the seconds of its stages.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Stats {
    /// Rule instances ground, over all rules, hard and soft.
    pub instances: usize,
    /// CNF variables: two per uncertain cell plus the auxiliary `t<n>`/`s<n>` ones.
    pub variables: u32,
    /// Hard clauses of the CNF, the no-new-conflict clauses included.
    pub hard_clauses: usize,
    /// Weighted unit soft literals, after merging instances that share a literal.
    pub soft_literals: usize,
    /// Independent components solved (one when decomposition is off).
    pub components: usize,
    /// Wall-clock seconds of each stage.
    pub seconds: StageSeconds,
}

/// Wall-clock seconds spent in each stage of [`run`].
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct StageSeconds {
    /// Grounding the rules over the map.
    pub ground: f64,
    /// Lowering the ground formulas to weighted CNF.
    pub lower: f64,
    /// Solving the weighted CNF, all components together.
    pub solve: f64,
    /// Judging every rule on the derived map, to check the solver's result.
    pub certify: f64,
}

/// Why [`derive()`] or [`run`] gave no map.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum DeriveError {
    /// Grounding failed: e.g. a hard rule folds to `false` at a cell, or the timeout passed while grounding.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Ground(#[from] GroundError),
    /// Solving failed: e.g. the hard rules contradict each other on this map ([`SolveError::Infeasible`]).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Solve(#[from] SolveError),
    /// The map alone needs more than the memory limit ([`check_size`]), e.g. a 100000 × 100000 map under `--max-memory 1G`.
    #[error(transparent)]
    #[diagnostic(transparent)]
    TooLarge(#[from] Box<TooLarge>),
    /// The result failed its check (a bug): e.g. the lower bound is above the falsified weight of the model.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Uncertified(Box<Uncertified>),
    /// After a timeout, the fused states kept where solving stopped break a hard rule.
    #[error(transparent)]
    #[diagnostic(transparent)]
    HardRuleUnmet(Box<HardRuleUnmet>),
}

/// The timeout cut off a part of the map before any model of it was found,
/// and the fused states kept there break a hard rule: no map is given, since
/// a derived map must satisfy every hard rule.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error(
    "the timeout passed before a map satisfying every hard rule was found: \
     {falsified} instance(s) of the hard rule `{rule}` are falsified by the fused states kept where solving stopped"
)]
#[diagnostic(
    code(gridlore::derive::hard_rule_unmet),
    help("raise --timeout (or drop it): with time to finish, the solver finds a map that satisfies the hard rules")
)]
pub struct HardRuleUnmet {
    /// The first hard rule, in program order, with a falsified instance.
    pub rule: String,
    /// How many of its instances the derived map falsifies.
    pub falsified: u64,
}

/// An internal error: the result failed the check against the rule semantics.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("internal error, the result is not trustworthy: {problem}")]
#[diagnostic(
    code(gridlore::derive::uncertified),
    help("this is a bug in gridlore; please report it with the map and the rules")
)]
pub struct Uncertified {
    /// Which two figures disagreed, and their values.
    pub problem: String,
}

/// The weight of the soft rule instances that do not hold on `derived`, each
/// rule judged at every cell of the map straight from the checked program
/// ([`Reasoner::holds`]), independently of grounding, lowering and solving.
/// Weights are scaled by their rules' priority `levels`.
pub fn semantic_falsified_weight(
    program: &Program,
    fused: &CategoricalMap,
    evidence: Option<&Evidence>,
    derived: &CategoricalMap,
    levels: &Levels,
) -> u64 {
    use rayon::prelude::*;
    let reasoner = Reasoner { program, fused, assumed: derived, evidence };
    (0..fused.height())
        .into_par_iter()
        .map(|y| {
            let mut sum = 0u64;
            for x in 0..fused.width() {
                let c = crate::map::Cell::new(x, y);
                for rule in &program.rules {
                    if matches!(rule.weight, RuleWeight::Hard) {
                        continue;
                    }
                    if let Some((false, w)) = reasoner.holds_weighted(rule, c) {
                        sum += w * levels.scale_of(rule.priority);
                    }
                }
            }
            sum
        })
        .sum()
}

/// A map too large for the memory limit whatever the rules, refused before grounding.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error(
    "the {width} × {height} map alone needs {} (limit {}): the map, its derived copy and the index of \
     its {uncertain} uncertain cells, before any rule is ground",
    human_bytes(*bytes), human_bytes(*limit)
)]
#[diagnostic(
    code(gridlore::derive::too_large),
    help(
        "derive it in tiles from a `.npy` map (`solve --tile auto`), read a window at a time; or raise the \
         limit with `--max-memory SIZE` (e.g. `--max-memory 32G`) if the machine has the memory, or crop \
         the map, or map it at a coarser resolution"
    )
)]
pub struct TooLarge {
    /// Map width in cells.
    pub width: u32,
    /// Map height in cells.
    pub height: u32,
    /// Number of cells fused as Θ or ∅.
    pub uncertain: u64,
    /// What the map alone needs ([`crate::ground::estimate::map_bytes`]).
    pub bytes: u64,
    /// The memory limit in bytes (`--max-memory`).
    pub limit: u64,
}

/// Refuses a map whose cells alone are above `limit` bytes. Everything else
/// is accounted for while grounding ([`crate::ground::ground_within`]), from what is really
/// built: the upper bound of [`crate::ground::estimate::estimate`] is 2.7–5.7
/// times the real peak on the shipped and simulated maps, and would refuse jobs that fit.
///
/// # Errors
/// [`TooLarge`] when the map alone needs more than `limit`.
pub fn check_size(map: &CategoricalMap, limit: Option<u64>) -> Result<(), Box<TooLarge>> {
    let Some(limit) = limit else { return Ok(()) };
    let bytes = map_bytes(map);
    if bytes > limit {
        let uncertain = map.cells().iter().filter(|s| s.is_uncertain()).count() as u64;
        return Err(Box::new(TooLarge { width: map.width(), height: map.height(), uncertain, bytes, limit }));
    }
    Ok(())
}

/// Grounds and lowers: the weighted CNF of a program over a map.
///
/// # Errors
/// [`GroundError::HardRuleViolated`] when the fused map already contradicts a hard rule at some cell, or
/// [`GroundError::WeightOverflow`] when the instance weights add up beyond 64 bits (no timeout or memory limit
/// applies).
pub fn compile(
    program: &Program,
    map: &CategoricalMap,
    encoding: CardEncoding,
) -> Result<(Grounding, WeightedCnf), GroundError> {
    compile_within(program, map, None, encoding, &Budget::default())
}

/// [`compile`], stopped when `budget` runs out while grounding.
///
/// # Errors
/// Those of [`crate::ground::ground_within`].
pub fn compile_within(
    program: &Program,
    map: &CategoricalMap,
    evidence: Option<&Evidence>,
    encoding: CardEncoding,
    budget: &Budget,
) -> Result<(Grounding, WeightedCnf), GroundError> {
    let g =
        ground_with_evidence(program, map, evidence, budget).map_err(|e| with_reasons(program, map, evidence, e))?;
    let cnf = lower(program, &g, encoding);
    Ok((g, cnf))
}

/// A violated hard rule's instances with the reasons on the fused map: the
/// body judged with every cell as fused (one assumed map among all, and
/// none satisfies it), naming its window and the fixed cells against it.
pub(crate) fn with_reasons(
    program: &Program,
    map: &CategoricalMap,
    evidence: Option<&Evidence>,
    e: GroundError,
) -> GroundError {
    let GroundError::HardRuleViolated { mut violations, total } = e else { return e };
    let reasoner = Reasoner { program, fused: map, assumed: map, evidence };
    for v in &mut violations {
        let Some(rule) = program.rules.iter().find(|r| r.name == v.rule) else { continue };
        if let Some(j) = reasoner.judge(rule, v.cell) {
            v.why = j.guard.into_iter().chain(j.body).collect();
        }
    }
    GroundError::HardRuleViolated { violations, total }
}

/// Everything one run produced, for explanations and exports.
pub struct Run {
    /// The instances and formulas ground from the program over the fused map.
    pub grounding: Grounding,
    /// The weighted CNF lowered from `grounding`.
    pub cnf: WeightedCnf,
    /// The value of every CNF variable in the solution.
    pub model: Vec<bool>,
    /// The derived map and its figures.
    pub derivation: Derivation,
    /// The fused masses the rules read (see [`DeriveOptions::evidence`]).
    pub evidence: Option<Arc<Evidence>>,
}

/// Derives the map: the assumed states of an optimal (or, after a timeout, the best found) assignment.
///
/// # Errors
/// Those of [`run`]: the map alone too large for the memory limit, grounding or solving failed (a hard rule the map
/// contradicts, a timeout while grounding), the result failed its check, or a timeout left a hard rule unmet.
pub fn derive(program: &Program, map: &CategoricalMap, options: &DeriveOptions) -> Result<Derivation, DeriveError> {
    run(program, map, options).map(|r| r.derivation)
}

/// [`derive()`], keeping the grounding, the CNF and the model.
///
/// # Errors
/// [`DeriveError::TooLarge`] ([`check_size`]); [`DeriveError::Ground`] from [`crate::ground::ground_within`] (also timeout or memory
/// limit); [`DeriveError::Solve`] (e.g. [`SolveError::Infeasible`]); [`DeriveError::Uncertified`] if the result fails
/// its check; [`DeriveError::HardRuleUnmet`] when a timeout left fused states breaking a hard rule.
pub fn run(program: &Program, map: &CategoricalMap, options: &DeriveOptions) -> Result<Run, DeriveError> {
    // The timeout covers the whole job: the clock starts before the size check.
    let start = Instant::now();
    let deadline = Deadline::from(start, options.solve.timeout);
    check_size(map, options.memory_limit)?;
    let t0 = Instant::now();
    let budget = Budget { deadline, memory: options.memory_limit };
    let evidence = options.evidence.as_deref();
    let g =
        ground_with_evidence(program, map, evidence, &budget).map_err(|e| with_reasons(program, map, evidence, e))?;
    let t1 = Instant::now();
    // Lowering is one pass over the nodes and is not cut; past the deadline
    // the solver keeps the fused states at once.
    let cnf = lower(program, &g, options.encoding);
    let t2 = Instant::now();
    let fallback = keep_fused(&g, map);
    let sol = solve_until(&cnf, &fallback, &options.solve, &deadline)?;
    let t3 = Instant::now();

    let derived = derived_map(&g, map, &sol.model);
    let value = |l: Lit| sol.model[l.var().idx()] != l.is_neg();
    let mut per_rule: Vec<RuleOutcome> = program
        .rules
        .iter()
        .zip(&g.dropped)
        .map(|(r, &dropped)| RuleOutcome {
            rule: r.name.clone(),
            instances: 0,
            satisfied: 0,
            falsified: 0,
            falsified_weight: 0,
            dropped,
        })
        .collect();
    let (mut satisfied_weight, mut falsified_weight) = (0, 0);
    for (i, inst) in g.instances.iter().enumerate() {
        let out = &mut per_rule[inst.rule as usize];
        out.instances += 1;
        let w = g.weight(program, i).unwrap_or(0);
        let scaled = g.scaled_weight(program, i).unwrap_or(0);
        if g.formulas.eval(inst.body, &value) {
            out.satisfied += 1;
            satisfied_weight += scaled;
        } else {
            out.falsified += 1;
            out.falsified_weight += w;
            falsified_weight += scaled;
        }
    }
    let stats = Stats {
        instances: g.instances.len(),
        variables: cnf.n_vars,
        hard_clauses: cnf.hard.len(),
        soft_literals: cnf.soft.len(),
        components: sol.components,
        seconds: StageSeconds {
            ground: (t1 - t0).as_secs_f64(),
            lower: (t2 - t1).as_secs_f64(),
            solve: (t3 - t2).as_secs_f64(),
            certify: 0.0,
        },
    };
    // The certificate: the rules judged on the derived map directly, without formulas or CNF.
    let t4 = Instant::now();
    let judged = match options.certify {
        Certify::Formulas => falsified_weight,
        Certify::Rules => semantic_falsified_weight(program, map, evidence, &derived, &g.levels),
    };
    let certify_seconds = t4.elapsed().as_secs_f64();
    let unsound = |problem: String| DeriveError::Uncertified(Box::new(Uncertified { problem }));
    if judged != falsified_weight {
        return Err(unsound(format!(
            "the rules judged on the derived map falsify weight {judged}, the ground formulas {falsified_weight}"
        )));
    }
    if sol.lower_bound > falsified_weight {
        return Err(unsound(format!(
            "the solver's lower bound {} is above the weight {falsified_weight} its model falsifies",
            sol.lower_bound
        )));
    }
    if sol.optimal && sol.cost != falsified_weight {
        return Err(unsound(format!(
            "the solver proved cost {} optimal, but its model falsifies weight {falsified_weight}",
            sol.cost
        )));
    }
    // A proven model satisfies every hard clause; a cut-off one may keep fused states that break a hard rule.
    hard_rules_met(program, &per_rule)?;
    let mut stats = stats;
    stats.seconds.certify = certify_seconds;
    let levels = level_outcomes(&g.levels, falsified_weight, sol.lower_bound);
    let derivation = Derivation {
        derived,
        levels,
        optimal: sol.lower_bound == falsified_weight,
        satisfied_weight,
        falsified_weight,
        lower_bound: sol.lower_bound,
        per_rule,
        stats,
    };
    Ok(Run { grounding: g, cnf, model: sol.model, derivation, evidence: options.evidence.clone() })
}

/// Each priority level's share of a scaled falsified weight and lower bound, highest level first.
pub(crate) fn level_outcomes(levels: &Levels, falsified: u64, lower_bound: u64) -> Vec<LevelOutcome> {
    levels
        .iter()
        .zip(levels.split(falsified))
        .zip(levels.split(lower_bound))
        .map(|((l, falsified_weight), lower_bound)| LevelOutcome {
            priority: l.priority,
            falsified_weight,
            lower_bound,
        })
        .collect()
}

/// A proven model satisfies every hard clause; a cut-off one may keep fused states that break a hard rule.
///
/// # Errors
/// [`DeriveError::HardRuleUnmet`] naming the first hard rule, in program order, with a falsified instance.
pub(crate) fn hard_rules_met(program: &Program, per_rule: &[RuleOutcome]) -> Result<(), DeriveError> {
    let unmet = program.rules.iter().zip(per_rule).find(|(r, out)| r.weight == RuleWeight::Hard && out.falsified > 0);
    match unmet {
        Some((rule, out)) => Err(DeriveError::HardRuleUnmet(Box::new(HardRuleUnmet {
            rule: rule.name.clone(),
            falsified: out.falsified as u64,
        }))),
        None => Ok(()),
    }
}

/// The assignment in which every uncertain cell keeps its fused state (auxiliary variables false).
pub fn keep_fused(g: &Grounding, map: &CategoricalMap) -> Vec<bool> {
    let mut model = vec![false; g.cells.n_vars() as usize];
    for (d, c) in g.cells.uncertain().iter().enumerate() {
        let m = map.get(*c).mask();
        model[CellVars::empty_var(d as u32).idx()] = m & 1 == 1;
        model[CellVars::occupied_var(d as u32).idx()] = m & 2 == 2;
    }
    model
}

/// The map with every uncertain cell set to its assumed state in `model`.
pub fn derived_map(g: &Grounding, map: &CategoricalMap, model: &[bool]) -> CategoricalMap {
    let mut derived = map.clone();
    for (d, c) in g.cells.uncertain().iter().enumerate() {
        let e = model[CellVars::empty_var(d as u32).idx()];
        let o = model[CellVars::occupied_var(d as u32).idx()];
        *derived.get_mut(*c) = CellVars::state_of(e, o);
    }
    debug_assert!(derived.cells().iter().zip(map.cells()).all(|(d, y)| *d != State::Conflict || *y == State::Conflict));
    derived
}
