//! Snapshots of the weighted CNF each rule compiles to on small maps, in the
//! readable form `gridlore show --cell` prints: instances with their formulas,
//! soft literals and hard clauses, with cell variables named `e(x,y)` / `o(x,y)`.

use gridlore::check;
use gridlore::derive::compile;
use gridlore::format::parse_text_map;
use gridlore::ir::Program;
use gridlore::lower::encode::card::CardEncoding;
use gridlore::lower::names::listing;

fn only_rule(source: &str, rule: &str, overrides: &[(&str, &str)]) -> Program {
    let overrides: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    let mut p = check::load("rules", source, &overrides).expect("rules check").program;
    p.rules.retain(|r| r.name == rule);
    assert_eq!(p.rules.len(), 1, "rule {rule} exists");
    p
}

fn cnf_listing(program: &Program, map_text: &str, encoding: CardEncoding) -> String {
    let map = parse_text_map(map_text).expect("map");
    let (g, cnf) = compile(program, &map, encoding).expect("compile");
    format!("{map_text}\n{}", listing(program, &g, &cnf))
}

const FIG_1D: &str = "....#\n.?..#\n....#\n##?##\n....!\n";
/// Four fixed empty and four uncertain neighbours around (2,1): the empty rule needs a counter.
const EMPTY_COUNT: &str = ".??..\n.?!?.\n.....\n";
const UNEXPLORED: &str = "???.\n???.\n???#\n";
const CHAIRS: &str = include_str!("../../../examples/chairs.map");

#[test]
fn office_rules_on_figure_1d() {
    for rule in ["default", "empty", "wall"] {
        let p = only_rule(gridlore::OFFICE_RULES, rule, &[]);
        insta::assert_snapshot!(format!("office_{rule}"), cnf_listing(&p, FIG_1D, CardEncoding::SeqCounter));
    }
    let p = only_rule(gridlore::OFFICE_RULES, "unexplored", &[]);
    insta::assert_snapshot!("office_unexplored", cnf_listing(&p, UNEXPLORED, CardEncoding::SeqCounter));
}

#[test]
fn empty_rule_counts_with_both_encodings() {
    let p = only_rule(gridlore::OFFICE_RULES, "empty", &[]);
    insta::assert_snapshot!("office_empty_seqcounter", cnf_listing(&p, EMPTY_COUNT, CardEncoding::SeqCounter));
    insta::assert_snapshot!("office_empty_totalizer", cnf_listing(&p, EMPTY_COUNT, CardEncoding::Totalizer));
}

#[test]
fn furniture_rules_on_the_chairs_example() {
    let source = include_str!("../../../rules/furniture.rules");
    for rule in ["chair_leg", "desk"] {
        let p = only_rule(source, rule, &[]);
        insta::assert_snapshot!(format!("furniture_{rule}"), cnf_listing(&p, CHAIRS, CardEncoding::SeqCounter));
    }
    // The background rules on a map small enough to read: a free room with one unseen cell.
    for rule in ["default", "empty"] {
        let p = only_rule(source, rule, &[]);
        insta::assert_snapshot!(
            format!("furniture_{rule}"),
            cnf_listing(&p, "....\n.?..\n..!.\n", CardEncoding::SeqCounter)
        );
    }
}

#[test]
fn comparisons_and_regions() {
    let source = "rule more_free weight 2 {\n  then count(n in vonneumann(1): cell(n) is empty) > \
                  count(n in vonneumann(1): cell(n) is occupied)\n}\n\
                  rule twice weight 3 {\n  then 2 * count(n in here: cell(n) is occupied) - \
                  count(n in vonneumann(1): cell(n) is empty) >= 1\n}\n\
                  rule pocket weight 4 * size(r) {\n  for each r in regions(unknown, vonneumann, max 3)\n  \
                  when all(n in border(r): fused(n) is empty)\n  then all(n in r: cell(n) is empty)\n}\n";
    // The pocket's border has a wall on the first map, none on the last; on the second the
    // multiple of the middle cell meets two uncertain neighbours.
    for (rule, map) in
        [("more_free", ".?..\n.?#.\n....\n"), ("twice", ".#.\n???\n.#.\n"), ("pocket", ".?..\n.?..\n....\n")]
    {
        let p = only_rule(source, rule, &[]);
        insta::assert_snapshot!(format!("language_{rule}"), cnf_listing(&p, map, CardEncoding::SeqCounter));
    }
}

/// Two priority levels: the level-1 rule's weight is scaled by one more than the
/// level-0 total (3 instances of weight 2: factor 7), in the soft literals and the offset.
#[test]
fn priority_levels() {
    let source = "param top: int = 1\n\
                  rule keep weight 2 {\n  then cell(here) is fused(here)\n}\n\
                  rule wall weight 3 @ top {\n  \
                  when count(n in vonneumann(1): fused(n) is occupied) >= 1\n  then cell(here) is occupied\n}\n";
    let p = check::load("rules", source, &[]).expect("rules check").program;
    insta::assert_snapshot!("language_priorities", cnf_listing(&p, ".?#\n.?.\n#?.\n", CardEncoding::SeqCounter));
}

/// Mass-scaled weights on a 3 × 1 mass map: 10 · m(o) rounded per instance
/// (4.5 → 5, 0.4 → dropped), so the soft literals carry 5, 1 and the keep rule's 2.
#[test]
fn mass_scaled_weights() {
    use gridlore::map::evidence::Evidence;
    use gridlore::map::{Mass, MassMap};
    let source = "rule keep weight 2 {\n  then cell(here) is fused(here)\n}\n\
                  rule wall weight 10 * mass(here, occupied) {\n  at unknown\n  then cell(here) is occupied\n}\n";
    let p = check::load("rules", source, &[]).expect("rules check").program;
    let masses = MassMap::from_cells(
        3,
        1,
        vec![Mass::new(0.0, 0.05, 0.45, 0.5), Mass::new(0.0, 0.2, 0.04, 0.76), Mass::new(0.0, 0.3, 0.1, 0.6)],
    )
    .expect("shape");
    let map = masses.map(Mass::categorize);
    let evidence = Evidence::of_masses(&masses);
    let budget = gridlore::ground::Budget::default();
    let (g, cnf) = gridlore::derive::compile_within(&p, &map, Some(&evidence), CardEncoding::SeqCounter, &budget)
        .expect("compile");
    assert_eq!(g.dropped, vec![0, 1]);
    insta::assert_snapshot!("language_mass_weights", listing(&p, &g, &cnf));
}

/// `revise occupied weight 2`: the occupied cells get variables and the no-new-conflict clause,
/// and a soft literal keeps each; the speck rule may clear the lone wall at (1,1).
#[test]
fn revised_occupied_cells() {
    let source = "revise occupied weight 2\n\
                  rule speck weight 3 {\n  at occupied\n  \
                  when count(n in vonneumann(1): fused(n) is empty) >= 4\n  then cell(here) is empty\n}\n";
    let p = check::load("rules", source, &[]).expect("rules check").program;
    insta::assert_snapshot!("language_revise", cnf_listing(&p, "...\n.#.\n..#\n", CardEncoding::SeqCounter));
}
