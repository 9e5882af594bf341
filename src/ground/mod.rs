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

/// A ground program that cannot be satisfied: a hard rule is false whatever the assumed states.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("hard rule `{rule}` cannot hold at cell {cell}: the fused map already contradicts it")]
#[diagnostic(
    code(gridlore::ground::hard_rule_violated),
    help("turn the rule into a soft rule with a weight, or narrow its guard")
)]
pub struct GroundError {
    pub rule: String,
    pub cell: Cell,
}

/// Grounds every rule of `program` over `map`.
pub fn ground(program: &Program, map: &CategoricalMap) -> Result<Grounding, GroundError> {
    let cells = CellVars::new(map);
    let mut formulas = Formulas::new();
    let mut instances = Vec::new();
    let eval = Evaluator::new(program, map, &cells);
    for c in map.positions() {
        for (r, rule) in program.rules.iter().enumerate() {
            if let Some(body) = instance_at(&eval, &mut formulas, rule, c) {
                if rule.weight == RuleWeight::Hard && body == NodeId::FALSE {
                    return Err(GroundError { rule: rule.name.clone(), cell: c });
                }
                instances.push(Instance { rule: r as u32, cell: c, body });
            }
        }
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
