//! Comparisons of counts, shifted cells, patterns around a cell, regions and
//! scaled weights: the optimum against brute-force enumeration of the rule
//! semantics on random tiny maps, and the paper's baseline filter written as rules.

use crate::support::{brute_force_ir, map_from_rows};
use gridlore::check;
use gridlore::derive::{derive, DeriveOptions};
use gridlore::eval::baseline::baseline;
use gridlore::generate::rng::Rng;
use gridlore::map::{CategoricalMap, Cell, Grid, State};

fn program(source: &str) -> gridlore::ir::Program {
    check::load("language.rules", source, &[]).expect("rules").program
}

/// A random map of 2..5 × 2..5 cells with 1..4 uncertain cells (so that brute force stays small).
fn random_map(rng: &mut Rng, uncertain: u64) -> CategoricalMap {
    let (w, h) = (rng.range(2, 5) as u32, rng.range(2, 5) as u32);
    let n = (w * h) as usize;
    let mut cells: Vec<State> = (0..n).map(|_| if rng.chance(0.45) { State::Occupied } else { State::Empty }).collect();
    for _ in 0..rng.range(1, uncertain) {
        let i = rng.range(0, n as u64 - 1) as usize;
        cells[i] = if rng.chance(0.6) { State::Unknown } else { State::Conflict };
    }
    Grid::from_cells(w, h, cells).expect("shape")
}

/// On 150 random maps the derivation is optimal and equals brute force; the
/// rule at `rule` must have instances on more than 10 of them.
fn matches_brute_force(p: &gridlore::ir::Program, rule: usize, seed: u64, uncertain: u64) {
    let mut rng = Rng::new(seed);
    let mut fired = 0;
    for _ in 0..150 {
        let map = random_map(&mut rng, uncertain);
        let d = derive(p, &map, &DeriveOptions::default()).expect("derive");
        assert!(d.optimal);
        assert_eq!(d.falsified_weight, brute_force_ir(p, &map), "{map:?}");
        fired += usize::from(d.per_rule[rule].instances > 0);
    }
    assert!(fired > 10, "rule {rule} fired on {fired} maps only");
}

const KEEP: &str = "rule keep weight 2 {\n  then cell(here) is fused(here)\n}\n";

#[test]
fn counts_compared_with_counts_match_brute_force() {
    let p = program(&format!(
        "{KEEP}param k: int = 1\n\
         rule more_free weight 3 {{\n  \
           when count(n in moore(1): fused(n) is empty) > count(n in moore(1): fused(n) is occupied)\n  \
           then count(n in moore(1): cell(n) is empty) >= count(n in moore(1): cell(n) is occupied) + k\n}}\n\
         rule twice weight 5 {{\n  \
           then 2 * count(n in vonneumann(1): cell(n) is occupied) - count(n in moore(1): cell(n) is empty) >= 0\n}}\n\
         rule balance weight 1 {{\n  \
           then count(n in vonneumann(1): cell(n) is empty) == count(n in vonneumann(1): cell(n) is occupied)\n}}\n\
         rule uneven weight 1 {{\n  \
           then -count(n in moore(1): cell(n) is unknown) != -(count(n in here: cell(n) is empty) * 3)\n}}\n"
    ));
    matches_brute_force(&p, 1, 31, 4);
    matches_brute_force(&p, 2, 32, 4);
}

#[test]
fn shifted_cells_and_patterns_around_a_cell_match_brute_force() {
    let p = program(&format!(
        "{KEEP}rule right weight 3 {{\n  \
           when fused(here + (1, 0)) is occupied or fused(here + (-1, 0)) is occupied\n  \
           then cell(here + (0, 1)) is empty or cell(here) is fused(here + (1, 0))\n}}\n\
         rule around weight 4 {{\n  \
           then all(n in vonneumann(1): count(m in moore(1) around n: cell(m) is empty) >= 2)\n}}\n\
         rule far weight 1 {{\n  \
           when count(n in rect(2, 2) around here + (1, 1): fused(n) is occupied) >= 1\n  \
           then cell(here + (1, 1) + (0, -1)) is occupied\n}}\n"
    ));
    matches_brute_force(&p, 1, 41, 4);
    matches_brute_force(&p, 2, 42, 4);
}

#[test]
fn a_shifted_cell_off_the_grid_has_no_state() {
    // One row: the cell to the left of (0,0) and every cell above are off the grid.
    let map = map_from_rows(&["?#"]);
    let p = program(
        "rule off weight 1 {\n  when fused(here + (-1, 0)) is any or fused(here + (0, 1)) is any\n  then false\n}\n\
         rule off_not weight 1 {\n  when fused(here + (-1, 0)) is not any\n  then cell(here + (0, 5)) is not empty\n}\n",
    );
    let d = derive(&p, &map, &DeriveOptions::default()).expect("derive");
    assert_eq!(d.per_rule[0].instances, 0, "no state off the grid");
    assert_eq!(d.per_rule[1].instances, 1);
    assert_eq!(d.per_rule[1].falsified, 0, "`is not` holds off the grid");
}

/// The components of cells in `states`, 4- or 8-connected, by repeated
/// relabelling until nothing changes (an independent, slow reading of regions).
fn components(map: &CategoricalMap, states: &[State], moore: bool) -> Vec<Vec<Cell>> {
    let cells: Vec<Cell> = map.positions().filter(|c| states.contains(map.get(*c))).collect();
    let mut label: Vec<usize> = (0..cells.len()).collect();
    let touches = |a: Cell, b: Cell| {
        let (dx, dy) = (a.x.abs_diff(b.x), a.y.abs_diff(b.y));
        if moore {
            dx.max(dy) == 1
        } else {
            dx + dy == 1
        }
    };
    loop {
        let mut changed = false;
        for i in 0..cells.len() {
            for j in 0..cells.len() {
                if touches(cells[i], cells[j]) && label[j] < label[i] {
                    label[i] = label[j];
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    let mut out: Vec<Vec<Cell>> = Vec::new();
    for l in 0..cells.len() {
        let members: Vec<Cell> = (0..cells.len()).filter(|&i| label[i] == l).map(|i| cells[i]).collect();
        if !members.is_empty() {
            out.push(members);
        }
    }
    out
}

#[test]
fn regions_match_brute_force_and_their_components() {
    let source = format!(
        "{KEEP}rule pocket weight 2 * size(r) - 1 {{\n  \
           for each r in regions({{unknown, conflict}}, vonneumann, max 3)\n  \
           when count(n in border(r): fused(n) is empty) >= count(n in border(r): fused(n) is occupied)\n  \
           then all(n in r: cell(n) is empty)\n}}\n\
         rule blob weight 3 {{\n  \
           for each r in regions({{occupied, unknown}}, moore, max 4)\n  \
           when size(r) >= 2\n  \
           then count(n in r: cell(n) is occupied) * 2 >= size(r)\n}}\n"
    );
    let p = program(&source);
    matches_brute_force(&p, 1, 51, 5);
    matches_brute_force(&p, 2, 52, 5);
    // Instances: one per component of at most `max` cells (and, for blob, of 2 cells or more).
    let mut rng = Rng::new(53);
    for _ in 0..150 {
        let map = random_map(&mut rng, 5);
        let d = derive(&p, &map, &DeriveOptions::default()).expect("derive");
        let pockets = components(&map, &[State::Unknown, State::Conflict], false);
        let blobs = components(&map, &[State::Occupied, State::Unknown], true);
        let small = |cs: &[Vec<Cell>], lo: usize, hi: usize| cs.iter().filter(|c| (lo..=hi).contains(&c.len())).count();
        let pocket_instances = small(&pockets, 1, 3);
        assert_eq!(d.per_rule[2].instances, small(&blobs, 2, 4), "{map:?}");
        // A pocket instance may be dropped only when its guard fails.
        assert!(d.per_rule[1].instances <= pocket_instances, "{map:?}");
    }
}

#[test]
fn a_region_instance_is_reported_at_its_first_cell_with_a_scaled_weight() {
    let map = map_from_rows(&["......", ".??...", ".?....", "......", "...??.", "......"]);
    let p = program(
        "rule pocket weight 10 * size(r) {\n  for each r in regions(unknown, vonneumann, max 5)\n  \
         when all(n in border(r): fused(n) is empty)\n  then all(n in r: cell(n) is occupied)\n}\n\
         rule keep weight 100 {\n  then cell(here) is fused(here)\n}\n",
    );
    let d = derive(&p, &map, &DeriveOptions::default()).expect("derive");
    assert_eq!(d.per_rule[0].instances, 2);
    // Keeping the five cells costs 30 + 20 (the pockets), less than changing them (5 × 100).
    assert_eq!(d.falsified_weight, 50);
    let (g, _) =
        gridlore::derive::compile(&p, &map, gridlore::lower::encode::card::CardEncoding::SeqCounter).expect("compile");
    let anchors: Vec<(Cell, Option<u64>)> =
        g.instances.iter().enumerate().filter(|(_, i)| i.rule == 0).map(|(k, i)| (i.cell, g.weight(&p, k))).collect();
    // Rows count upward: the lower pocket (row 1) comes first, each at its bottom-left cell.
    assert_eq!(anchors, vec![(Cell::new(3, 1), Some(20)), (Cell::new(1, 3), Some(30))]);
}

#[test]
fn the_baseline_rules_are_the_baseline_filter() {
    let p = program(include_str!("../../../rules/baseline.rules"));
    let mut rng = Rng::new(61);
    let (mut compared, mut kept_unknown) = (0, 0);
    for round in 0..300 {
        // Sizes from 1 × 1 up, all four states anywhere.
        let (w, h) =
            if round < 4 { (1 + round % 2, 1 + round / 2) } else { (rng.range(1, 9) as u32, rng.range(1, 9) as u32) };
        let cells: Vec<State> = (0..w * h).map(|_| State::ALL[rng.range(0, 3) as usize]).collect();
        let map = Grid::from_cells(w, h, cells).expect("shape");
        let d = derive(&p, &map, &DeriveOptions::default()).expect("derive");
        assert!(d.optimal);
        assert_eq!(d.falsified_weight, 0);
        let filtered = baseline(&map);
        for c in map.positions() {
            let (derived, expected) = (*d.derived.get(c), *filtered.get(c));
            if *map.get(c) == State::Unknown && expected == State::Conflict {
                // The one documented difference: no new conflicts.
                assert_eq!(derived, State::Unknown, "{map:?} at {c}");
                kept_unknown += 1;
            } else {
                assert_eq!(derived, expected, "{map:?} at {c}");
                compared += 1;
            }
        }
    }
    assert!(compared > 3000 && kept_unknown > 10, "{compared} cells compared, {kept_unknown} kept unknown");
}

#[test]
fn the_rooms_rules_fill_walls_and_clear_grazed_floor() {
    let p = program(include_str!("../../../rules/rooms.rules"));
    // A wall seen from above and below (its inside unknown), a conflict cell amid free
    // floor, and an unknown pocket in a room.
    let map = map_from_rows(&[
        "..........",
        "#########.",
        "#???????#.",
        "#########.",
        "..........",
        "...!......",
        "......?...",
        "..........",
    ]);
    let d = derive(&p, &map, &DeriveOptions::default()).expect("derive");
    assert!(d.optimal);
    for x in 1..8 {
        assert_eq!(*d.derived.get(Cell::new(x, 5)), State::Occupied, "wall inside at ({x},5)");
    }
    assert_eq!(*d.derived.get(Cell::new(3, 2)), State::Empty, "grazed floor");
    assert_eq!(*d.derived.get(Cell::new(6, 1)), State::Empty, "pocket");
    let fired = |name: &str| d.per_rule.iter().find(|r| r.rule == name).map_or(0, |r| r.instances);
    // One instance per unknown cell of the wall; the two lone uncertain cells are pockets.
    assert_eq!((fired("wall_inside"), fired("pocket"), fired("free_majority")), (7, 2, 1));
}

/// A cell that no weighted instance mentions keeps its fused state, with every
/// solving path: any state is optimal there, and a derived map must not claim
/// an unknown cell no rule touched is empty (the first model in counting order).
#[test]
fn cells_no_rule_mentions_keep_their_fused_state() {
    let p = program(
        "rule beside_wall weight 1 {\n  at uncertain\n  when fused(here + (1, 0)) is occupied\n  \
         then cell(here) is empty\n}\n",
    );
    let map = map_from_rows(&["?.!#", "!?.."]);
    for decompose in [true, false] {
        let mut options = DeriveOptions::default();
        options.solve.decompose = decompose;
        let d = derive(&p, &map, &options).expect("derive");
        assert_eq!(d.per_rule[0].instances, 1);
        for (x, y, state) in [(0, 1, State::Unknown), (0, 0, State::Conflict), (1, 0, State::Unknown)] {
            assert_eq!(*d.derived.get(Cell::new(x, y)), state, "({x},{y}), decompose {decompose}");
        }
        assert_eq!(*d.derived.get(Cell::new(2, 1)), State::Empty);
    }
}
