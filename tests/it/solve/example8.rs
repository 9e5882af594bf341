//! The paper's Example 8: with unexplored > wall > empty > default, the map of
//! Fig. 1d becomes the map of Fig. 3b.

use crate::support;

use gridlore::derive::{run, DeriveOptions};
use gridlore::explain::{decisions, explain_cell};
use gridlore::map::{Cell, State};
use support::map_from_rows;
use support::office::{office_program, OfficeParams};

const FIG_1D: [&str; 5] = ["....#", ".?..#", "....#", "##?##", "....!"];

#[test]
fn figure_1d_becomes_figure_3b() {
    let map = map_from_rows(&FIG_1D);
    let program = office_program(&OfficeParams::default());
    let r = run(&program, &map, &DeriveOptions::default()).expect("derive");
    let d = &r.derivation;
    assert!(d.optimal);
    assert_eq!(*d.derived.get(Cell::new(1, 3)), State::Empty);
    assert_eq!(*d.derived.get(Cell::new(2, 1)), State::Occupied);
    assert_eq!(*d.derived.get(Cell::new(4, 0)), State::Occupied);
    assert_eq!(d.derived, map_from_rows(&["....#", "....#", "....#", "#####", "....#"]));
    // Every uncertain cell gave up its default rule (weight 1 each) and (2,1) its empty rule (5).
    assert_eq!(d.falsified_weight, 3 + 5);
    let by_rule: Vec<(&str, u64)> = d.per_rule.iter().map(|r| (r.rule.as_str(), r.falsified_weight)).collect();
    assert_eq!(by_rule, vec![("default", 3), ("empty", 5), ("wall", 0), ("unexplored", 0)]);

    let deciders: Vec<(u32, u32, Option<String>)> =
        decisions(&program, &map, &r).into_iter().map(|x| (x.cell.0, x.cell.1, x.rule)).collect();
    assert_eq!(deciders, vec![(4, 0, Some("wall".into())), (2, 1, Some("wall".into())), (1, 3, Some("empty".into()))]);
}

#[test]
fn explanation_of_cell_1_3() {
    let map = map_from_rows(&FIG_1D);
    let program = office_program(&OfficeParams::default());
    let r = run(&program, &map, &DeriveOptions::default()).expect("derive");
    let report = explain_cell(&program, &map, &r, Cell::new(1, 3), gridlore::explain::strength::DEFAULT_MASS_SCALE);
    assert_eq!(report.fused, State::Unknown);
    assert_eq!(report.derived, State::Empty);
    let empty = report.instances.iter().find(|i| i.rule == "empty" && i.at == (1, 3)).expect("empty instance");
    assert!(empty.satisfied);
    assert!(
        empty.reasons.contains(&"8 of 8 neighbours fused empty (needs ≥ 3, 37.5% of 8)".to_owned()),
        "{:?}",
        empty.reasons
    );
    assert!(
        empty.reasons.contains(&"8 of 8 neighbours assumed empty (needs ≥ 6, 75% of 8)".to_owned()),
        "{:?}",
        empty.reasons
    );
    let default = report.instances.iter().find(|i| i.rule == "default" && i.at == (1, 3)).expect("default instance");
    assert!(!default.satisfied);
    // Keeping the cell unknown trades the empty rule (5) for the default rule (1): 4 more.
    let cost = |s: State| report.counterfactuals.iter().find(|c| c.state == s).and_then(|c| c.extra_cost);
    assert_eq!(cost(State::Unknown), Some(4));
    assert_eq!(cost(State::Occupied), Some(5));
    assert_eq!(cost(State::Conflict), None, "a cell fused unknown may not become a conflict");
}

/// A cell fused ∅ has no `E ∨ O` clause, so rules that read only E
/// (`{empty, unknown}`) and only O (`{occupied, unknown}`) put its two
/// variables in different components: forcing a state must re-solve both.
#[test]
fn counterfactuals_of_a_conflict_cell_whose_variables_lie_apart() {
    let source = "rule e weight 3 {\n  at conflict\n  then cell(here) is {empty, unknown}\n}\n\
                  rule o weight 2 {\n  at conflict\n  then cell(here) is {occupied, unknown}\n}\n";
    let program = gridlore::check::load("apart.rules", source, &[]).expect("rules").program;
    let map = map_from_rows(&["...", ".!.", "..."]);
    let r = run(&program, &map, &DeriveOptions::default()).expect("derive");
    assert_eq!(*r.derivation.derived.get(Cell::new(1, 1)), State::Unknown);
    assert_eq!(r.derivation.falsified_weight, 0);
    let report = explain_cell(&program, &map, &r, Cell::new(1, 1), gridlore::explain::strength::DEFAULT_MASS_SCALE);
    let cost = |s: State| report.counterfactuals.iter().find(|c| c.state == s).and_then(|c| c.extra_cost);
    assert_eq!(cost(State::Empty), Some(2), "empty falsifies rule o");
    assert_eq!(cost(State::Occupied), Some(3), "occupied falsifies rule e");
    assert_eq!(cost(State::Conflict), Some(5), "conflict falsifies both");
}
