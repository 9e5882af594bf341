//! Grounding: a checked rule program over a fused map becomes ground instances.
//!
//! Every rule is instantiated at each cell of its scope; guards are decided on
//! the fused map; bodies become formulas over the two variables of each
//! uncertain cell ([`cells`]). Fixed cells are constants and never variables.

pub mod cells;
pub mod estimate;
pub mod eval;
pub mod formula;
pub mod limit;
pub mod line_counts;
pub(crate) mod part;
pub mod patterns;
pub mod regions;

use crate::cnf::Levels;
use crate::ir::{Program, Rule, RuleWeight};
use crate::map::evidence::Evidence;
use crate::map::{CategoricalMap, Cell};
use cells::CellVars;
use eval::Evaluator;
use formula::{Formulas, NodeId};
use patterns::{family_windows, Env};
use regions::Region;
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// One instance of a rule at a cell: a soft (or hard) constraint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// Index of the rule in the program.
    pub rule: u32,
    /// The cell the instance is anchored at (`here`).
    pub cell: Cell,
    /// The body; `TRUE` when always satisfied, `FALSE` when never.
    pub body: NodeId,
}

/// All instances of a program over one map.
#[derive(Debug)]
pub struct Grounding {
    /// The hash-consed formula nodes every instance body points into.
    pub formulas: Formulas,
    /// The uncertain cells and their two variables each (E, O).
    pub cells: CellVars,
    /// Every instance, cells in row order, at each cell the rules in program
    /// order (a region's instance at its anchor, its first cell).
    pub instances: Vec<Instance>,
    /// The weights of the instances of rules weighted per instance
    /// ([`RuleWeight::Scaled`]), by index into `instances`.
    pub scaled: FxHashMap<u32, u64>,
    /// Per rule, the instances dropped because their scaled weight is below 1.
    pub dropped: Vec<usize>,
    /// The priority levels of the soft rules, with the scale of each.
    pub levels: Levels,
}

/// A ground program that cannot be solved.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum GroundError {
    /// A hard rule is false whatever the assumed states: `rule r { when true then false }`.
    #[error("{}", violations_text(violations, *total))]
    #[diagnostic(
        code(gridlore::ground::hard_rule_violated),
        help("turn the rule into a soft rule with a weight, or narrow its guard")
    )]
    HardRuleViolated {
        /// The violated instances of hard rules, the first [`MAX_LISTED`] in row order.
        violations: Vec<Violation>,
        /// How many instances of hard rules are violated in all.
        total: usize,
    },
    /// The weights of all instances add up beyond 64 bits: `param w: weight = 9223372036854775808`.
    #[error(
        "the rule instances weigh {total} in all, more than the largest weight gridlore can add up \
         ({}); rule `{rule}` alone weighs {rule_total}",
        MAX_TOTAL_WEIGHT
    )]
    #[diagnostic(
        code(gridlore::ground::weight_overflow),
        help("use smaller weights: only their ratios matter (a weight above the sum of all lighter ones acts as a priority)")
    )]
    WeightOverflow {
        /// The rule whose instances weigh the most.
        rule: String,
        /// That rule's weight summed over its instances.
        rule_total: u128,
        /// Every instance's weight summed.
        total: u128,
    },
    /// Weights on several priority levels that, each level scaled above all lower ones, add up
    /// beyond 64 bits: three levels of rules with a million instances each.
    #[error(
        "the rules' weights do not fit in 64 bits once level @{priority} is scaled above the {} below it \
         (rules {}): with priorities, each level's weights are multiplied by one more than the total \
         weight of all lower levels",
        if *levels > 2 { "levels" } else { "level" },
        rules.iter().map(|r| format!("`{r}`")).collect::<Vec<_>>().join(", ")
    )]
    #[diagnostic(
        code(gridlore::ground::priority_overflow),
        help("use fewer priority levels, or smaller weights on the lower levels (only their ratios matter); a hard rule needs no level")
    )]
    PriorityOverflow {
        /// The level whose scale broke the limit.
        priority: i64,
        /// Its rules.
        rules: Vec<String>,
        /// How many levels the program has.
        levels: usize,
    },
    /// The deadline passed before every row was ground: `solve big.png --timeout 5`
    /// when grounding the map alone takes longer than five seconds.
    #[error("the timeout ({seconds} s) passed while grounding, after {rows_done} of {rows} rows: no map was derived")]
    #[diagnostic(
        code(gridlore::ground::timeout),
        help(
            "raise --timeout: the timeout covers grounding and lowering too, and this map takes longer to ground; \
             or crop the map, or use smaller patterns and windows"
        )
    )]
    Timeout {
        /// The timeout the deadline came from.
        seconds: f64,
        /// Rows of the map ground when the clock was read.
        rows_done: u32,
        /// Rows of the map.
        rows: u32,
    },
    /// The job projected from what grounding built passed the memory limit:
    /// `solve big.png --max-memory 100M` when the size estimate let it start.
    #[error(
        "after {rows_done} of {rows} rows, grounding had built {nodes} formula nodes, {}a job of about {} \
         (limit {}): it would not fit",
        if rows_done < rows { "already " } else { "" },
        estimate::human_bytes(*projected), estimate::human_bytes(*limit)
    )]
    #[diagnostic(
        code(gridlore::ground::too_large),
        help(
            "derive the map in tiles (`solve --tile auto`), which need memory for a few tiles only; or raise \
             the limit with `--max-memory SIZE` (e.g. `--max-memory 32G`) if the machine has the memory, \
             or crop the map, or use smaller patterns and windows"
        )
    )]
    TooLarge {
        /// Bytes the whole job would need, projected from what was built so far.
        projected: u64,
        /// The memory limit in bytes.
        limit: u64,
        /// Formula nodes built so far.
        nodes: u64,
        /// Rows of the map ground so far.
        rows_done: u32,
        /// Rows of the map.
        rows: u32,
    },
}

/// What may stop grounding before the last row: a deadline and a memory
/// limit on the whole job (see [`estimate::projected_bytes`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Budget {
    /// When grounding must stop, with the timeout it came from (for the message).
    pub deadline: crate::deadline::Deadline,
    /// The most bytes the whole job may need; `None`: no limit.
    pub memory: Option<u64>,
}

/// The most all instances may weigh together: one below `u64::MAX`, so that
/// the old WCNF format's `top` (the total plus one) is a `u64` too.
pub const MAX_TOTAL_WEIGHT: u64 = u64::MAX - 1;

/// Rows ground between two readings of the clock: a map of at most this many
/// rows is always ground whole. The sizes are checked after every row.
pub const ROWS_PER_CHECK: u32 = 16;

/// Violated cells listed in an error, at most.
pub const MAX_LISTED: usize = 20;

/// An instance of a hard rule that no assumed map satisfies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Violation {
    /// The rule's name.
    pub rule: String,
    /// The instance's cell.
    pub cell: Cell,
    /// Why, in the rule's own terms on the fused map (its window or placement and the fixed cells
    /// against it); filled by [`crate::derive::compile_within`], empty from grounding alone.
    pub why: Vec<String>,
}

fn violations_text(violations: &[Violation], total: usize) -> String {
    // Each rule once, in the order of its first violation (violations are in row order, rules interleave).
    let mut rules: Vec<&str> = Vec::new();
    for v in violations {
        if !rules.contains(&v.rule.as_str()) {
            rules.push(v.rule.as_str());
        }
    }
    let names: Vec<String> = rules.iter().map(|r| format!("`{r}`")).collect();
    let cells: Vec<String> = violations.iter().map(|v| v.cell.to_string()).collect();
    let whom =
        if names.len() == 1 { format!("hard rule {}", names[0]) } else { format!("hard rules {}", names.join(", ")) };
    let at = match total {
        1 => format!("cell {}", cells.join(", ")),
        n if n > cells.len() => format!("{n} cells, among them {}", cells.join(", ")),
        n => format!("{n} cells: {}", cells.join(", ")),
    };
    let mut text = format!("{whom} cannot hold at {at}: the fused map already contradicts it");
    for v in violations.iter().filter(|v| !v.why.is_empty()) {
        text.push_str(&format!("\n`{}` at {}:", v.rule, v.cell));
        for line in &v.why {
            text.push_str(&format!("\n  {line}"));
        }
    }
    text
}

/// Grounds every rule of `program` over `map`.
///
/// # Errors
/// A hard rule the fused map contradicts, or weights that add up beyond 64 bits.
pub fn ground(program: &Program, map: &CategoricalMap) -> Result<Grounding, GroundError> {
    ground_within(program, map, &Budget::default())
}

/// [`ground`], stopped when `budget` runs out: the projected job after every
/// row and once complete, the clock every [`ROWS_PER_CHECK`] rows.
///
/// # Errors
/// Those of [`ground`], and [`GroundError::Timeout`] or [`GroundError::TooLarge`].
pub fn ground_within(program: &Program, map: &CategoricalMap, budget: &Budget) -> Result<Grounding, GroundError> {
    ground_with_evidence(program, map, None, budget)
}

/// [`ground_within`] with the fused masses that `mass(...)` tests read (`None`: all of a
/// cell's mass is on its fused state).
///
/// # Errors
/// Those of [`ground_within`].
pub fn ground_with_evidence(
    program: &Program,
    map: &CategoricalMap,
    evidence: Option<&Evidence>,
    budget: &Budget,
) -> Result<Grounding, GroundError> {
    let cells = CellVars::new(map, program.variable_states());
    let mut formulas = Formulas::new();
    let mut instances = Vec::new();
    let mut eval = Evaluator::new(program, map, &cells);
    eval.evidence = evidence;
    let mut violated: Vec<(u32, Cell)> = Vec::new();
    let mut weight_of_rule = vec![0u128; program.rules.len()];
    let mut scaled = FxHashMap::default();
    let mut dropped = vec![0; program.rules.len()];
    // The regions of each `for each` rule, with the next one to instantiate.
    let mut regions: Vec<(Vec<Arc<Region>>, usize)> = program
        .rules
        .iter()
        .map(|r| (r.each.as_ref().map(|e| regions::find(map, &e.regions).regions).unwrap_or_default(), 0))
        .collect();
    let rows = map.height();
    // The job projected from what is built so far, against the memory limit.
    let fits = |formulas: &Formulas, instances: usize, rows_done: u32| -> Result<(), GroundError> {
        let Some(limit) = budget.memory else { return Ok(()) };
        let projected = estimate::projected_bytes(formulas.sizes(), instances as u64, map, eval.lines.bytes());
        if projected <= limit {
            return Ok(());
        }
        let nodes = formulas.sizes().nodes;
        Err(GroundError::TooLarge { projected, limit, nodes, rows_done, rows })
    };
    for y in 0..rows {
        fits(&formulas, instances.len(), y)?;
        if y > 0 && y % ROWS_PER_CHECK == 0 && budget.deadline.passed() {
            let seconds = budget.deadline.timeout().map_or(0.0, |t| t.as_secs_f64());
            return Err(GroundError::Timeout { seconds, rows_done: y, rows });
        }
        for x in 0..map.width() {
            let c = Cell::new(x, y);
            for (r, rule) in program.rules.iter().enumerate() {
                let region = if rule.each.is_some() {
                    let (found, next) = &mut regions[r];
                    match found.get(*next) {
                        Some(region) if region.anchor() == c => {
                            *next += 1;
                            Some(region.clone())
                        }
                        _ => continue,
                    }
                } else {
                    None
                };
                let (body, weight) = match instance_of(&eval, &mut formulas, rule, c, region) {
                    AtCell::Instance(body, weight) => (body, weight),
                    AtCell::Dropped => {
                        dropped[r] += 1;
                        continue;
                    }
                    AtCell::Nothing => continue,
                };
                match rule.weight {
                    RuleWeight::Hard if body == NodeId::FALSE => violated.push((r as u32, c)),
                    RuleWeight::Hard => {}
                    _ => weight_of_rule[r] += u128::from(weight),
                }
                if matches!(rule.weight, RuleWeight::Scaled(_)) {
                    scaled.insert(instances.len() as u32, weight);
                }
                instances.push(Instance { rule: r as u32, cell: c, body });
            }
        }
    }
    fits(&formulas, instances.len(), rows)?;
    if !violated.is_empty() {
        let violations = violated
            .iter()
            .take(MAX_LISTED)
            .map(|(r, c)| Violation { rule: program.rules[*r as usize].name.clone(), cell: *c, why: Vec::new() })
            .collect();
        return Err(GroundError::HardRuleViolated { violations, total: violated.len() });
    }
    let levels = levels_of(program, &weight_of_rule)?;
    Ok(Grounding { formulas, cells, instances, scaled, dropped, levels })
}

/// The priority levels of the soft rules, from their instances' weights per
/// rule; an error when the weights, scaled by their levels, add up beyond
/// [`MAX_TOTAL_WEIGHT`].
pub(crate) fn levels_of(program: &Program, weight_of_rule: &[u128]) -> Result<Levels, GroundError> {
    let soft = || program.rules.iter().zip(weight_of_rule).filter(|(r, _)| r.weight != RuleWeight::Hard);
    let totals = soft().map(|(r, w)| (r.priority, u64::try_from(*w).unwrap_or(u64::MAX))).collect();
    let broken = match Levels::of(totals, MAX_TOTAL_WEIGHT) {
        Ok(levels) => return Ok(levels),
        Err(priority) => priority,
    };
    let total: u128 = weight_of_rule.iter().sum();
    let mut priorities: Vec<i64> = soft().map(|(r, _)| r.priority).collect();
    priorities.sort_unstable();
    priorities.dedup();
    if total > u128::from(MAX_TOTAL_WEIGHT) || priorities.len() < 2 {
        let (rule, rule_total) = soft().max_by_key(|(_, w)| **w).map(|(r, w)| (r.name.clone(), *w)).unwrap_or_default();
        return Err(GroundError::WeightOverflow { rule, rule_total, total });
    }
    // The scales multiply: the weights fit, but not once `broken` is scaled above the levels below it.
    let rules = soft().filter(|(r, _)| r.priority == broken).map(|(r, _)| r.name.clone()).collect();
    Err(GroundError::PriorityOverflow { priority: broken, rules, levels: priorities.len() })
}

/// What a rule has at a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtCell {
    /// No instance: the cell is outside the scope, or the guard fails.
    Nothing,
    /// An instance whose scaled weight is below 1 (`weight 10 * mass(here, occupied)`
    /// at m = 0.04): dropped, and counted.
    Dropped,
    /// An instance: its body and weight (0 for a hard rule).
    Instance(NodeId, u64),
}

/// What `rule` has at `c`; `region` is the region of a `for each` rule anchored at `c`.
pub fn instance_of(
    eval: &Evaluator<'_>,
    f: &mut Formulas,
    rule: &Rule,
    c: Cell,
    region: Option<Arc<Region>>,
) -> AtCell {
    if !rule.scope.contains(*eval.map.get(c)) {
        return AtCell::Nothing;
    }
    let mut env = Env::new(c, rule.vars.len());
    env.region = region;
    match rule.weight.of_instance(|e| eval.value(&mut env, e)) {
        Some(weight) => instance_body(eval, f, rule, &mut env).map_or(AtCell::Nothing, |b| AtCell::Instance(b, weight)),
        None if guard_holds(eval, rule, &mut env) => AtCell::Dropped,
        None => AtCell::Nothing,
    }
}

/// Whether the guard holds at the instance (for some window of a binder),
/// without building the body.
fn guard_holds(eval: &Evaluator<'_>, rule: &Rule, env: &mut Env) -> bool {
    let Some(binder) = &rule.binder else { return eval.decide(env, &rule.guard) };
    let slot = binder.var.0 as usize;
    family_windows(eval.program, eval.map, env.here, &binder.family).into_iter().any(|w| {
        env.windows[slot] = Some(w);
        eval.decide(env, &rule.guard)
    })
}

fn instance_body(eval: &Evaluator<'_>, f: &mut Formulas, rule: &Rule, env: &mut Env) -> Option<NodeId> {
    let c = env.here;
    match &rule.binder {
        None => eval.decide(env, &rule.guard).then(|| eval.expr(f, env, &rule.body)),
        Some(binder) => {
            let slot = binder.var.0 as usize;
            let mut bodies = Vec::new();
            for w in family_windows(eval.program, eval.map, c, &binder.family) {
                env.windows[slot] = Some(w);
                if eval.decide(env, &rule.guard) {
                    bodies.push(eval.expr(f, env, &rule.body));
                }
            }
            (!bodies.is_empty()).then(|| f.or(bodies))
        }
    }
}

impl Grounding {
    /// The weight of instance `i` in the objective, its rule's weight times the
    /// scale of the rule's priority level: `None` for a hard rule's.
    pub fn scaled_weight(&self, program: &Program, i: usize) -> Option<u64> {
        let rule = &program.rules[self.instances[i].rule as usize];
        self.weight(program, i).map(|w| w * self.levels.scale_of(rule.priority))
    }

    /// The weight of instance `i` as written: `None` for a hard rule's.
    pub fn weight(&self, program: &Program, i: usize) -> Option<u64> {
        match program.rules[self.instances[i].rule as usize].weight {
            RuleWeight::Hard => None,
            RuleWeight::Soft(w) => Some(w),
            RuleWeight::Scaled(_) => Some(self.scaled.get(&(i as u32)).copied().unwrap_or(0)),
        }
    }

    /// Instances per rule, in program order.
    pub fn counts_per_rule(&self, n_rules: usize) -> Vec<usize> {
        let mut counts = vec![0; n_rules];
        for i in &self.instances {
            counts[i.rule as usize] += 1;
        }
        counts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaved_violations_name_each_rule_once() {
        let v = |rule: &str, x| Violation { rule: rule.into(), cell: Cell::new(x, 0), why: Vec::new() };
        let text = violations_text(&[v("a", 0), v("b", 1), v("a", 2)], 3);
        assert!(text.starts_with("hard rules `a`, `b` cannot hold at 3 cells: (0,0), (1,0), (2,0)"), "{text}");
    }
    use crate::deadline::Deadline;
    use crate::map::{Grid, State};
    use std::time::{Duration, Instant};

    fn program(source: &str) -> Program {
        crate::check::analyse(source, &[]).expect("valid program").program
    }

    const RULE: &str = "rule r weight 1 { then count(n in moore(1): cell(n) is empty) >= 3 }";

    #[test]
    fn a_passed_deadline_stops_after_the_first_rows() {
        let p = program(RULE);
        let passed = Budget { deadline: Deadline::from(Instant::now(), Some(Duration::ZERO)), memory: None };
        let tall = Grid::filled(5, 3 * ROWS_PER_CHECK, State::Unknown);
        match ground_within(&p, &tall, &passed) {
            Err(GroundError::Timeout { rows_done, rows, .. }) => {
                assert_eq!((rows_done, rows), (ROWS_PER_CHECK, tall.height()))
            }
            other => panic!("expected a timeout, got {other:?}"),
        }
        // A map of ROWS_PER_CHECK rows is ground whole, and like `ground`.
        let short = Grid::filled(5, ROWS_PER_CHECK, State::Unknown);
        let g = ground_within(&p, &short, &passed).expect("ground whole");
        assert_eq!(g.instances, ground(&p, &short).expect("ground").instances);
        let later = Budget { deadline: Deadline::after(Some(Duration::from_secs(3600))), memory: None };
        assert!(ground_within(&p, &tall, &later).is_ok());
    }

    #[test]
    fn the_memory_limit_stops_at_the_row_that_passes_it() {
        let p = program(RULE);
        let map = Grid::filled(20, 40, State::Unknown);
        let whole = ground(&p, &map).expect("ground");
        let full = estimate::projected_bytes(whole.formulas.sizes(), whole.instances.len() as u64, &map, 0);
        // Exactly enough: the whole job fits.
        let exact = Budget { deadline: Deadline::NONE, memory: Some(full) };
        assert!(ground_within(&p, &map, &exact).is_ok());
        // Half of it: stopped part way, with the projection of what was built, just above the limit.
        let half = Budget { deadline: Deadline::NONE, memory: Some(full / 2) };
        match ground_within(&p, &map, &half) {
            Err(GroundError::TooLarge { projected, limit, rows_done, rows, .. }) => {
                assert!(projected > limit && projected < full, "{projected} {limit} {full}");
                assert!(rows_done > 0 && rows_done < rows, "{rows_done} of {rows}");
            }
            other => panic!("expected too_large, got {other:?}"),
        }
        // One byte short: the check after the last row refuses it.
        let short = Budget { deadline: Deadline::NONE, memory: Some(full - 1) };
        assert!(matches!(ground_within(&p, &map, &short), Err(GroundError::TooLarge { rows_done: 40, .. })));
    }
}
