//! What a derivation reports, as `solve --json` prints it: one shape shared by
//! the command line and the Python package.

use crate::derive::{Derivation, LevelOutcome, RuleOutcome};
use crate::map::CategoricalMap;

#[derive(serde::Serialize)]
struct Summary<'a> {
    width: u32,
    height: u32,
    satisfied_weight: u64,
    falsified_weight: u64,
    lower_bound: u64,
    optimal: bool,
    instances: usize,
    variables: u32,
    clauses: usize,
    soft_literals: usize,
    components: usize,
    changed_cells: usize,
    seconds: Seconds,
    /// Per priority level, highest first (one entry, level 0, without `@`).
    levels: &'a [LevelOutcome],
    per_rule: &'a [RuleOutcome],
}

#[derive(serde::Serialize)]
struct Seconds {
    ground: f64,
    lower: f64,
    solve: f64,
    write: f64,
}

/// How many cells the derivation changed.
pub fn changed(map: &CategoricalMap, d: &Derivation) -> usize {
    map.cells().iter().zip(d.derived.cells()).filter(|(a, b)| a != b).count()
}

/// The one-line JSON object of `solve --json`, fields in this order; `write` is the
/// seconds spent writing the output.
pub fn solve_json(map: &CategoricalMap, d: &Derivation, write: f64) -> String {
    let s = &d.stats;
    let summary = Summary {
        width: map.width(),
        height: map.height(),
        satisfied_weight: d.satisfied_weight,
        falsified_weight: d.falsified_weight,
        lower_bound: d.lower_bound,
        optimal: d.optimal,
        instances: s.instances,
        variables: s.variables,
        clauses: s.hard_clauses + s.soft_literals,
        soft_literals: s.soft_literals,
        components: s.components,
        changed_cells: changed(map, d),
        seconds: Seconds { ground: s.seconds.ground, lower: s.seconds.lower, solve: s.seconds.solve, write },
        levels: &d.levels,
        per_rule: &d.per_rule,
    };
    serde_json::to_string(&summary).unwrap_or_default()
}
