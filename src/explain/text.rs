//! The explanations as text, as `gridlore explain --cell` prints them and the playground shows them.

use super::reasons::WhyNot;
use super::strength::KeepCost;
use super::CellReport;

/// The text of `explain --cell X,Y --why-not RULE`: the verdict on `rule` at the cell, one reason a line.
pub fn why_not_text(rule: &str, (x, y): (u32, u32), v: &WhyNot) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let (head, lines): (String, Vec<&str>) = match v {
        WhyNot::OutOfScope(why) => ("has no instance here".into(), vec![why]),
        WhyNot::NoRegion(why) => ("has no instance here (no region anchored at the cell)".into(), vec![why]),
        WhyNot::Dropped(why) => ("has no instance here".into(), vec![why]),
        WhyNot::Guard(why) => {
            ("has no instance here: its guard fails on the fused map".into(), why.iter().map(String::as_str).collect())
        }
        WhyNot::Judged(j) => {
            let verdict = if j.satisfied { "holds on the derived map" } else { "is FALSIFIED on the derived map" };
            let lines = j.guard.iter().map(|g| g.as_str()).chain(j.body.iter().map(String::as_str)).collect();
            (format!("has an instance here and {verdict}"), lines)
        }
    };
    let _ = writeln!(out, "rule {rule} at ({x},{y}) {head}");
    for l in lines {
        let _ = writeln!(out, "  {l}");
    }
    out
}

/// The text of `explain --cell X,Y`: the cell's fused and derived states, the instances that read it with
/// their reasons, a changed cell's derived masses and the cost of forcing each other state.
pub fn cell_text(r: &CellReport) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let (x, y) = r.cell;
    let _ = writeln!(out, "cell ({x},{y}): fused {}, derived {}", r.fused, r.derived);
    if r.revised {
        let _ = writeln!(
            out,
            "  revisable (`revise {}`): rules may change it, at the weight of its `revise_{}` instance",
            r.fused, r.fused
        );
    } else if r.fused.is_fixed() {
        let _ = writeln!(out, "  fixed by the fused map: rules never change it");
    }
    for i in &r.instances {
        let weight = match (i.weight, i.priority) {
            (None, _) => "hard".to_owned(),
            (Some(w), 0) => format!("weight {w}"),
            (Some(w), p) => format!("weight {w} @ {p}"),
        };
        let verdict = if i.satisfied { "satisfied" } else { "FALSIFIED" };
        let _ = writeln!(out, "  {} at ({},{}), {weight}: {verdict}", i.rule, i.at.0, i.at.1);
        for reason in &i.reasons {
            let _ = writeln!(out, "      {reason}");
        }
    }
    if let Some(m) = &r.derived_masses {
        let names = ["∅", "e", "o", "Θ"];
        let masses: Vec<String> =
            m.masses.iter().zip(names).filter(|(v, _)| **v > 0.0).map(|(v, n)| format!("m({n}) {v:.3}")).collect();
        let why = match m.keep_cost {
            KeepCost::Hard => format!("going back to {} alone would break a hard rule", r.fused),
            KeepCost::Weight(w) => {
                format!("going back to {} alone would lose {w} weight (mass scale {})", r.fused, m.scale)
            }
        };
        let _ = writeln!(out, "  derived masses: {}: {why}", masses.join(", "));
    }
    if !r.counterfactuals.is_empty() {
        let _ = writeln!(out, "  forcing another state:");
        for c in &r.counterfactuals {
            match c.extra_cost {
                Some(_) if !c.per_level.is_empty() => {
                    let changes: Vec<String> = c.per_level.iter().map(|(p, d)| format!("@{p} {d:+}")).collect();
                    let _ = writeln!(
                        out,
                        "      {:<9} changes the weight lost per level: {}",
                        c.state.name(),
                        changes.join(", ")
                    );
                }
                Some(cost) => {
                    let _ = writeln!(out, "      {:<9} costs {cost} more weight", c.state.name());
                }
                None => {
                    let _ = writeln!(out, "      {:<9} not allowed (no new conflicts, or hard rules)", c.state.name());
                }
            }
        }
    }
    out
}
