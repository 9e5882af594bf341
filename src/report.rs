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

/// What the summary says of the map's cells; counted tile by tile when the maps are not in memory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MapCounts {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Cells fused as Θ or ∅.
    pub uncertain: usize,
    /// Cells derived as Θ or ∅.
    pub uncertain_after: usize,
    /// Cells whose derived state is not the fused one.
    pub changed: usize,
}

impl MapCounts {
    /// The counts of a fused map and its derived map.
    pub fn of(map: &CategoricalMap, derived: &CategoricalMap) -> MapCounts {
        MapCounts {
            width: map.width(),
            height: map.height(),
            uncertain: map.cells().iter().filter(|c| c.is_uncertain()).count(),
            uncertain_after: derived.cells().iter().filter(|c| c.is_uncertain()).count(),
            changed: map.cells().iter().zip(derived.cells()).filter(|(a, b)| a != b).count(),
        }
    }
}

/// The one-line JSON object of `solve --json`, fields in this order; `write` is the
/// seconds spent writing the output.
pub fn solve_json(map: &CategoricalMap, d: &Derivation, write: f64) -> String {
    solve_json_of(&MapCounts::of(map, &d.derived), d, write)
}

/// [`solve_json`] from the counts.
pub fn solve_json_of(counts: &MapCounts, d: &Derivation, write: f64) -> String {
    let s = &d.stats;
    let summary = Summary {
        width: counts.width,
        height: counts.height,
        satisfied_weight: d.satisfied_weight,
        falsified_weight: d.falsified_weight,
        lower_bound: d.lower_bound,
        optimal: d.optimal,
        instances: s.instances,
        variables: s.variables,
        clauses: s.hard_clauses + s.soft_literals,
        soft_literals: s.soft_literals,
        components: s.components,
        changed_cells: counts.changed,
        seconds: Seconds { ground: s.seconds.ground, lower: s.seconds.lower, solve: s.seconds.solve, write },
        levels: &d.levels,
        per_rule: &d.per_rule,
    };
    serde_json::to_string(&summary).unwrap_or_default()
}

/// The summary `gridlore solve` prints: the map's size, the weights, the changed cells, the per-rule figures
/// (instances, satisfied, falsified, weight lost), the problem's size and the seconds of each stage; `name`
/// names the map and `write` is the seconds spent writing the output.
pub fn solve_text(name: &str, map: &CategoricalMap, d: &Derivation, write: f64) -> String {
    solve_text_of(name, &MapCounts::of(map, &d.derived), d, write)
}

/// [`solve_text`] from the counts.
pub fn solve_text_of(name: &str, counts: &MapCounts, d: &Derivation, write: f64) -> String {
    use std::fmt::Write;
    let s = &d.stats;
    let (uncertain, after) = (counts.uncertain, counts.uncertain_after);
    let mut out = String::new();
    let _ = writeln!(out, "{name}: {} × {} cells, {uncertain} uncertain", counts.width, counts.height);
    let verdict =
        if d.optimal { "optimal".to_owned() } else { format!("not proven optimal (lower bound {})", d.lower_bound) };
    if let [_] = d.levels[..] {
        let _ = writeln!(
            out,
            "falsified weight {} ({verdict}), satisfied weight {}",
            d.falsified_weight, d.satisfied_weight
        );
    } else {
        // A scaled total means nothing to a reader: each level in its rules' own weights.
        let levels: Vec<String> = d.levels.iter().map(|l| format!("@{} {}", l.priority, l.falsified_weight)).collect();
        let verdict = if d.optimal { "optimal".to_owned() } else { "not proven optimal".to_owned() };
        let _ = writeln!(out, "falsified weight per priority level: {} ({verdict})", levels.join(", "));
    }
    let _ = writeln!(out, "changed {} cells; uncertain cells left: {after}", counts.changed);
    let _ = writeln!(
        out,
        "{:<14} {:>10} {:>10} {:>10} {:>12}",
        "rule", "instances", "satisfied", "falsified", "weight lost"
    );
    for r in &d.per_rule {
        let _ = writeln!(
            out,
            "{:<14} {:>10} {:>10} {:>10} {:>12}",
            r.rule, r.instances, r.satisfied, r.falsified, r.falsified_weight
        );
    }
    for r in d.per_rule.iter().filter(|r| r.dropped > 0) {
        let _ = writeln!(out, "{}: {} instances dropped, their weight rounds below 1", r.rule, r.dropped);
    }
    let _ = writeln!(
        out,
        "{} instances, {} variables, {} hard clauses, {} soft literals, {} components",
        s.instances, s.variables, s.hard_clauses, s.soft_literals, s.components
    );
    let _ = writeln!(
        out,
        "seconds: ground {:.3}, lower {:.3}, solve {:.3}, write {:.3}",
        s.seconds.ground, s.seconds.lower, s.seconds.solve, write
    );
    out
}
