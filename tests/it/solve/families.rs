//! Families with orientations: `rects(w, h, rotations)` means the windows of
//! both `rects(w, h)` and `rects(h, w)`, checked by brute-force enumeration of
//! the rule semantics and against the same rule written with the two families.

use crate::support::{brute_force_ir, map_from_rows};
use gridlore::check;
use gridlore::derive::{derive, DeriveOptions};
use gridlore::generate::rng::Rng;
use gridlore::map::{CategoricalMap, Grid, State};

fn program(source: &str) -> gridlore::ir::Program {
    check::load("families.rules", source, &[]).expect("rules").program
}

fn random_map(rng: &mut Rng) -> CategoricalMap {
    let (w, h) = (rng.range(2, 5) as u32, rng.range(2, 5) as u32);
    let n = (w * h) as usize;
    let mut cells: Vec<State> = (0..n).map(|_| if rng.chance(0.4) { State::Occupied } else { State::Empty }).collect();
    for _ in 0..rng.range(1, 4) {
        let i = rng.range(0, n as u64 - 1) as usize;
        cells[i] = if rng.chance(0.6) { State::Unknown } else { State::Conflict };
    }
    Grid::from_cells(w, h, cells).expect("shape")
}

/// On 150 random maps `oriented` (whose rule 1 uses an orientation option)
/// is solved to the optimum of brute-force enumeration, and `spelled_out` (the
/// same rule without the option) has that optimum and as many instances.
fn agree_on_random_maps(oriented: &gridlore::ir::Program, spelled_out: &gridlore::ir::Program, seed: u64) {
    let mut rng = Rng::new(seed);
    let mut fired = 0;
    for _ in 0..150 {
        let map = random_map(&mut rng);
        let d = derive(oriented, &map, &DeriveOptions::default()).expect("derive");
        assert!(d.optimal);
        assert_eq!(d.falsified_weight, brute_force_ir(oriented, &map), "{map:?}");
        let e = derive(spelled_out, &map, &DeriveOptions::default()).expect("derive");
        assert_eq!(d.falsified_weight, e.falsified_weight, "{map:?}");
        assert_eq!(d.per_rule[1].instances, e.per_rule[1].instances, "{map:?}");
        fired += usize::from(d.per_rule[1].instances > 0);
    }
    assert!(fired > 10, "the rule fired on {fired} maps only");
}

const DEFAULT: &str = "rule keep weight 2 {\n  then cell(here) is fused(here)\n}\n";

#[test]
fn rotated_rects_are_both_orientations_on_random_maps() {
    let rotated = program(&format!(
        "{DEFAULT}rule block weight 3 {{\n  for some w in rects(3, 2, rotations)\n  \
         when count(n in w except here: fused(n) is occupied) >= 4\n  then all(n in w: cell(n) is occupied)\n}}\n"
    ));
    let both = program(&format!(
        "{DEFAULT}rule block weight 3 {{\n  when some(w in rects(3, 2): count(n in w except here: fused(n) is occupied) >= 4) \
         or some(w in rects(2, 3): count(n in w except here: fused(n) is occupied) >= 4)\n  \
         then some(w in rects(3, 2): count(n in w except here: fused(n) is occupied) >= 4 and all(n in w: cell(n) is occupied)) \
         or some(w in rects(2, 3): count(n in w except here: fused(n) is occupied) >= 4 and all(n in w: cell(n) is occupied))\n}}\n"
    ));
    agree_on_random_maps(&rotated, &both, 15);
}

#[test]
fn a_turned_rectangle_is_found_and_a_square_is_placed_once() {
    // A vertical 2 × 3 block of walls with one unknown cell: only the turned window sees it.
    let map = map_from_rows(&["....", ".##.", ".#?.", ".##.", "...."]);
    let rule = |family: &str| {
        program(&format!(
            "rule block weight 3 {{\n  for some w in {family}\n  \
             when count(n in w except here: fused(n) is occupied) >= 5\n  then all(n in w: cell(n) is occupied)\n}}\n"
        ))
    };
    let flat = derive(&rule("rects(3, 2)"), &map, &DeriveOptions::default()).expect("derive");
    let turned = derive(&rule("rects(3, 2, rotations)"), &map, &DeriveOptions::default()).expect("derive");
    let cell = gridlore::map::Cell::new(2, 2);
    assert_eq!(flat.per_rule[0].instances, 0);
    assert_eq!(turned.per_rule[0].instances, 1);
    assert_eq!(*turned.derived.get(cell), State::Occupied);
    // rects(2, 2, rotations) is rects(2, 2): the same IR, windows placed once.
    let family = |f: &str| rule(f).rules[0].binder.as_ref().map(|b| b.family.clone());
    assert_eq!(family("rects(2, 2, rotations)"), family("rects(2, 2)"));
    assert!(rule("rects(3, 2, rotations)").to_string().contains("rects(3, 2, rotations)"));
}

const ELL: &str = "stencil ell {\n  \"A.\"\n  \"AB\"\n}\n";
/// `ell` turned by hand: a quarter, a half and three quarters counter-clockwise.
const TURNED: [&str; 4] = [
    "stencil e0 {\n  \"A.\"\n  \"AB\"\n}\n",
    "stencil e1 {\n  \".B\"\n  \"AA\"\n}\n",
    "stencil e2 {\n  \"BA\"\n  \".A\"\n}\n",
    "stencil e3 {\n  \"AA\"\n  \"B.\"\n}\n",
];

#[test]
fn rotated_placements_are_the_four_turned_stencils_on_random_maps() {
    let when = |s: &str| format!("some(p in placements({s} on B): all(n in p.A: fused(n) is occupied))");
    let then = |s: &str| {
        format!(
            "some(p in placements({s} on B): all(n in p.A: fused(n) is occupied) and all(n in p: cell(n) is occupied))"
        )
    };
    let rotated = program(&format!(
        "{ELL}{DEFAULT}rule fill weight 3 {{\n  for some p in placements(ell on B, rotations)\n  \
         when all(n in p.A: fused(n) is occupied)\n  then all(n in p: cell(n) is occupied)\n}}\n"
    ));
    let names = ["e0", "e1", "e2", "e3"];
    let by_hand = program(&format!(
        "{}{DEFAULT}rule fill weight 3 {{\n  when {}\n  then {}\n}}\n",
        TURNED.concat(),
        names.map(when).join(" or "),
        names.map(then).join(" or ")
    ));
    agree_on_random_maps(&rotated, &by_hand, 27);
}

#[test]
fn symmetric_turns_are_placed_once() {
    let turns = |stencil: &str, option: &str| {
        let p = program(&format!(
            "{stencil}rule r weight 1 {{\n  then some(p in placements(ell, {option}): all(n in p: cell(n) is empty))\n}}\n"
        ));
        p.stencils[0]
            .turns(match option {
                "rotations" => gridlore::ir::Orientations::Rotations,
                _ => gridlore::ir::Orientations::Symmetries,
            })
            .len()
    };
    assert_eq!(turns(ELL, "rotations"), 4);
    assert_eq!(turns(ELL, "symmetries"), 8, "the mirrored L with its B is no turn of the L");
    let plain_ell = "stencil ell {\n  \"A.\"\n  \"AA\"\n}\n";
    assert_eq!(turns(plain_ell, "symmetries"), 4, "an unlabelled L's mirror image is one of its turns");
    let square = "stencil ell {\n  \"AA\"\n  \"AA\"\n}\n";
    assert_eq!(turns(square, "symmetries"), 1);
    let bar = "stencil ell {\n  \"AAA\"\n}\n";
    assert_eq!(turns(bar, "rotations"), 2);
    let p = program(&format!("{ELL}rule r weight 1 {{\n  for some p in placements(ell on B, symmetries)\n  then all(n in p: cell(n) is empty)\n}}\n"));
    assert!(p.to_string().contains("placements(ell on B, symmetries)"), "{p}");
}

/// `first(w)` and `last(w)` are the ends of a line window: leftmost and
/// rightmost for horizontal lines, bottom and top for vertical ones.
#[test]
fn line_window_ends() {
    let rule = |dir: &str, first: &str, last: &str| {
        program(&format!(
            "rule span weight 3 {{\n  for some w in lines(3, {dir})\n  \
             when fused(first(w)) is {first} and fused(last(w)) is {last}\n  then cell(here) is occupied\n}}\n"
        ))
    };
    let instances = |p: &gridlore::ir::Program, rows: &[&str]| {
        let map = map_from_rows(rows);
        let d = derive(p, &map, &DeriveOptions::default()).expect("derive");
        (d.per_rule[0].instances, d.derived)
    };
    let (n, derived) = instances(&rule("horizontal", "occupied", "empty"), &["#?."]);
    assert_eq!(n, 1);
    assert_eq!(*derived.get(gridlore::map::Cell::new(1, 0)), State::Occupied);
    assert_eq!(instances(&rule("horizontal", "empty", "occupied"), &["#?."]).0, 0, "first is the left end");
    // A column, top row first: `#` on top, `.` at the bottom.
    assert_eq!(instances(&rule("vertical", "empty", "occupied"), &["#", "?", "."]).0, 1, "first is the bottom end");
    assert_eq!(instances(&rule("vertical", "occupied", "empty"), &["#", "?", "."]).0, 0);
    assert!(rule("vertical", "empty", "occupied").to_string().contains("fused(first(w)) is empty"));
}

#[test]
fn a_range_of_line_lengths_is_every_length_on_random_maps() {
    let ranged = program(&format!(
        "{DEFAULT}rule span weight 3 {{\n  for some w in lines(2..3, horizontal, vertical)\n  \
         when fused(first(w)) is occupied and fused(last(w)) is occupied\n  then all(n in w: cell(n) is occupied)\n}}\n"
    ));
    let each = |family: &str| {
        format!(
            "some(w in {family}: fused(first(w)) is occupied and fused(last(w)) is occupied and all(n in w: cell(n) is occupied))"
        )
    };
    let guard =
        |family: &str| format!("some(w in {family}: fused(first(w)) is occupied and fused(last(w)) is occupied)");
    let spelled = program(&format!(
        "{DEFAULT}rule span weight 3 {{\n  when {} or {}\n  then {} or {}\n}}\n",
        guard("lines(2, horizontal, vertical)"),
        guard("lines(3, horizontal, vertical)"),
        each("lines(2, horizontal, vertical)"),
        each("lines(3, horizontal, vertical)")
    ));
    agree_on_random_maps(&ranged, &spelled, 16);
    // The windows: both lengths, in both directions, shorter first.
    let map = map_from_rows(&["#?#", "...", "..."]);
    let d = derive(&ranged, &map, &DeriveOptions::default()).expect("derive");
    assert_eq!(d.per_rule[1].instances, 1);
    assert_eq!(*d.derived.get(gridlore::map::Cell::new(1, 2)), State::Occupied);
}
