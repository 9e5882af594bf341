//! Grounding: a checked rule program over a fused map becomes ground instances.
//!
//! Every rule is instantiated at each cell of its scope; guards are decided on
//! the fused map; bodies become formulas over the two variables of each
//! uncertain cell ([`cells`]). Fixed cells are constants and never variables.

pub mod cells;
pub mod estimate;
pub mod eval;
pub mod formula;
pub mod line_counts;
pub mod patterns;

use crate::check::ir::{Program, Rule, RuleWeight};
use crate::map::{CategoricalMap, Cell};
use cells::CellVars;
use eval::Evaluator;
use formula::{Formulas, NodeId};
use patterns::{family_windows, Env};

/// One instance of a rule at a cell: a soft (or hard) constraint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// Index of the rule in the program.
    pub rule: u32,
    pub cell: Cell,
    /// The body; `TRUE` when always satisfied, `FALSE` when never.
    pub body: NodeId,
}

/// All instances of a program over one map.
#[derive(Debug)]
pub struct Grounding {
    pub formulas: Formulas,
    pub cells: CellVars,
    pub instances: Vec<Instance>,
}

/// A ground program that cannot be solved.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum GroundError {
    /// A hard rule is false whatever the assumed states: `rule r { when true then false }`.
    #[error(
        "hard rule `{rule}` cannot hold at {}: the fused map already contradicts it",
        cells_text(cells, *total)
    )]
    #[diagnostic(
        code(gridlore::ground::hard_rule_violated),
        help("turn the rule into a soft rule with a weight, or narrow its guard")
    )]
    HardRuleViolated {
        /// The first rule violated.
        rule: String,
        /// Its violated cells, the first [`MAX_LISTED`] of them.
        cells: Vec<Cell>,
        /// How many instances of hard rules are violated in all.
        total: usize,
    },
    /// The weights of all instances add up beyond 64 bits: `param w: weight = 9223372036854775808`.
    #[error(
        "the rule instances weigh {total} in all, more than the largest weight gridlore can add up \
         ({}); rule `{rule}` alone weighs {rule_total}",
        u64::MAX
    )]
    #[diagnostic(
        code(gridlore::ground::weight_overflow),
        help("use smaller weights: only their ratios matter (a weight above the sum of all lighter ones acts as a priority)")
    )]
    WeightOverflow { rule: String, rule_total: u128, total: u128 },
}

/// Violated cells listed in an error, at most.
pub const MAX_LISTED: usize = 20;

fn cells_text(cells: &[Cell], total: usize) -> String {
    let listed: Vec<String> = cells.iter().map(|c| c.to_string()).collect();
    match total {
        1 => format!("cell {}", listed.join(", ")),
        n if n > listed.len() => format!("{n} cells, among them {}", listed.join(", ")),
        n => format!("{n} cells: {}", listed.join(", ")),
    }
}

/// Grounds every rule of `program` over `map`.
pub fn ground(program: &Program, map: &CategoricalMap) -> Result<Grounding, GroundError> {
    let cells = CellVars::new(map);
    let mut formulas = Formulas::new();
    let mut instances = Vec::new();
    let eval = Evaluator::new(program, map, &cells);
    let mut violated: Vec<(u32, Cell)> = Vec::new();
    let mut weight_of_rule = vec![0u128; program.rules.len()];
    for c in map.positions() {
        for (r, rule) in program.rules.iter().enumerate() {
            if let Some(body) = instance_at(&eval, &mut formulas, rule, c) {
                match rule.weight {
                    RuleWeight::Hard if body == NodeId::FALSE => violated.push((r as u32, c)),
                    RuleWeight::Hard => {}
                    RuleWeight::Soft(w) => weight_of_rule[r] += w as u128,
                }
                instances.push(Instance { rule: r as u32, cell: c, body });
            }
        }
    }
    if let Some((first, _)) = violated.first() {
        let rule = program.rules[*first as usize].name.clone();
        let cells = violated.iter().filter(|(r, _)| r == first).map(|(_, c)| *c).take(MAX_LISTED).collect();
        return Err(GroundError::HardRuleViolated { rule, cells, total: violated.len() });
    }
    let total: u128 = weight_of_rule.iter().sum();
    if total > u64::MAX as u128 {
        let (heaviest, rule_total) =
            weight_of_rule.iter().enumerate().max_by_key(|(_, w)| **w).map(|(r, w)| (r, *w)).unwrap_or_default();
        return Err(GroundError::WeightOverflow { rule: program.rules[heaviest].name.clone(), rule_total, total });
    }
    Ok(Grounding { formulas, cells, instances })
}

/// The body of `rule`'s instance at `c`, or `None` when the rule is not instantiated there.
pub fn instance_at(eval: &Evaluator<'_>, f: &mut Formulas, rule: &Rule, c: Cell) -> Option<NodeId> {
    if !rule.scope.contains(*eval.map.get(c)) {
        return None;
    }
    let mut env = Env::new(c, rule.vars.len());
    match &rule.binder {
        None => eval.decide(&mut env, &rule.guard).then(|| eval.expr(f, &mut env, &rule.body)),
        Some(binder) => {
            let slot = binder.var.0 as usize;
            let mut bodies = Vec::new();
            for w in family_windows(eval.program, eval.map, c, &binder.family) {
                env.windows[slot] = Some(w);
                if eval.decide(&mut env, &rule.guard) {
                    bodies.push(eval.expr(f, &mut env, &rule.body));
                }
            }
            (!bodies.is_empty()).then(|| f.or(bodies))
        }
    }
}

impl Grounding {
    /// Instances per rule, in program order.
    pub fn counts_per_rule(&self, n_rules: usize) -> Vec<usize> {
        let mut counts = vec![0; n_rules];
        for i in &self.instances {
            counts[i.rule as usize] += 1;
        }
        counts
    }
}
