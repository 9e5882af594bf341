//! Revisable fixed cells (`revise empty|occupied weight W`): on random tiny
//! maps the optimum equals brute-force enumeration in which the revised cells
//! take any state but ∅, with flat and mass-scaled keeping weights; without a
//! revision nothing changes.

use crate::support::brute_force_with;
use gridlore::check;
use gridlore::derive::{derive, Certify, DeriveOptions};
use gridlore::generate::rng::Rng;
use gridlore::map::evidence::Evidence;
use gridlore::map::{Grid, Mass, MassMap, State};
use std::sync::Arc;

fn program(source: &str) -> gridlore::ir::Program {
    check::load("revise.rules", source, &[]).expect("rules").program
}

const RULES: &str = "\
rule keep weight 2 {
  then cell(here) is fused(here)
}
rule speck weight 3 {
  at occupied
  when count(n in vonneumann(1): fused(n) is empty) >= 2
  then cell(here) is empty
}
rule gap weight 2 {
  at {empty, unknown}
  when count(n in vonneumann(1): fused(n) is occupied) >= 2
  then cell(here) is occupied or count(n in vonneumann(1): cell(n) is occupied) <= 1
}
";

/// On categorical maps with both fixed states revised, every path agrees with
/// brute force; the revisions change the optimum on some maps.
#[test]
fn revisions_match_brute_force_on_random_maps() {
    let revised = program(&format!("{RULES}revise occupied weight 1\nrevise empty weight 2 @ 0\n"));
    let fixed = program(RULES);
    let mut rng = Rng::new(41);
    let (mut changed_optimum, mut cells_revised) = (0, 0);
    for i in 0..200 {
        let (w, h) = (rng.range(2, 3) as u32, rng.range(1, 2) as u32);
        let cells: Vec<State> = (0..w * h).map(|_| State::ALL[rng.range(0, 3) as usize]).collect();
        let map = Grid::from_cells(w, h, cells).expect("shape");
        let options = DeriveOptions { certify: Certify::Rules, ..DeriveOptions::default() };
        for decompose in [true, false] {
            let mut options = options.clone();
            options.solve.decompose = decompose;
            let d = derive(&revised, &map, &options).expect("derive");
            assert!(d.optimal);
            assert_eq!(vec![d.falsified_weight], brute_force_with(&revised, &map, None), "map {i}\n{map:?}");
            assert!(d
                .derived
                .cells()
                .iter()
                .zip(map.cells())
                .all(|(a, y)| *a != State::Conflict || *y == State::Conflict));
            cells_revised += map.cells().iter().zip(d.derived.cells()).filter(|(y, a)| y.is_fixed() && y != a).count();
        }
        let before = derive(&fixed, &map, &DeriveOptions::default()).expect("derive");
        changed_optimum += usize::from(before.falsified_weight != brute_force_with(&revised, &map, None)[0]);
    }
    assert!(
        changed_optimum > 10 && cells_revised > 10,
        "optimum changed {changed_optimum}, cells revised {cells_revised}"
    );
}

/// `revise occupied weight 6 * mass(here, occupied)`: weak walls give way
/// to the speck rule, strong ones do not; brute force with the same masses.
#[test]
fn mass_scaled_revision_matches_brute_force() {
    let p = program(&format!("{RULES}revise occupied weight 6 * mass(here, occupied)\n"));
    let mut rng = Rng::new(43);
    let (mut cleared, mut kept) = (0, 0);
    for i in 0..200 {
        let (w, h) = (rng.range(2, 3) as u32, rng.range(1, 2) as u32);
        let masses: Vec<Mass> = (0..w * h)
            .map(|_| {
                // Walls of evidence 0.3 to 1 (the rest spread evenly, so that o stays the largest).
                let o = [0.3, 0.4, 0.5, 0.7, 1.0][rng.range(0, 4) as usize];
                let rest = (1.0 - o) / 3.0;
                match rng.range(0, 2) {
                    0 => Mass::categorical(State::Empty),
                    1 => Mass::new(rest, rest, o, 1.0 - o - 2.0 * rest),
                    _ => Mass::new(0.0, 0.1, 0.2, 0.7),
                }
            })
            .collect();
        let masses = MassMap::from_cells(w, h, masses).expect("shape");
        let map = masses.map(Mass::categorize);
        let evidence = Evidence::of_masses(&masses);
        let options = DeriveOptions {
            evidence: Some(Arc::new(evidence.clone())),
            certify: Certify::Rules,
            ..DeriveOptions::default()
        };
        let d = derive(&p, &map, &options).expect("derive");
        assert!(d.optimal);
        assert_eq!(vec![d.falsified_weight], brute_force_with(&p, &map, Some(&evidence)), "map {i}\n{masses:?}");
        for (y, a) in map.cells().iter().zip(d.derived.cells()) {
            if *y == State::Occupied {
                if *a == State::Occupied {
                    kept += 1
                } else {
                    cleared += 1
                }
            }
        }
    }
    assert!(cleared > 5 && kept > 5, "cleared {cleared}, kept {kept}");
}

/// Without a `revise` the fixed cells have no variables: the WCNF of a
/// program is the same with a revision of a state the map does not have.
#[test]
fn a_revision_of_an_absent_state_changes_nothing() {
    let map = gridlore::format::parse_text_map("?.?\n.?.\n").expect("map");
    let encoding = gridlore::lower::encode::card::CardEncoding::SeqCounter;
    let (_, plain) = gridlore::derive::compile(&program(RULES), &map, encoding).expect("compile");
    let with = program(&format!("{RULES}revise occupied weight 4\n"));
    let (g, revised) = gridlore::derive::compile(&with, &map, encoding).expect("compile");
    assert_eq!(g.cells.n_vars(), 6);
    let text = |c: &gridlore::cnf::WeightedCnf| format!("{:?} {:?} {}", c.hard, c.soft, c.offset);
    assert_eq!(text(&plain), text(&revised));
}

/// The keep cost of every changed cell (what a derived `.npy`'s masses come
/// from) equals the rules judged afresh on the derived map with that one cell
/// put back, independently of formulas: the weight lost, or a broken hard rule.
#[test]
fn keep_costs_match_the_rules_judged_with_the_cell_put_back() {
    use gridlore::derive::{run, semantic_falsified_weight};
    use gridlore::explain::reasons::Reasoner;
    use gridlore::explain::strength::{keep_costs, KeepCost};
    let p = program(&format!(
        "{RULES}revise occupied weight 1\n\
         rule enclosed hard {{\n  at unknown\n  when count(n in vonneumann(1): fused(n) is empty) >= 3\n  \
         then cell(here) is empty\n}}\n"
    ));
    let mut rng = Rng::new(47);
    let (mut weighed, mut hard) = (0, 0);
    for i in 0..300 {
        let (w, h) = (rng.range(2, 4) as u32, rng.range(2, 3) as u32);
        let cells: Vec<State> = (0..w * h).map(|_| State::ALL[rng.range(0, 3) as usize]).collect();
        let map = Grid::from_cells(w, h, cells).expect("shape");
        let Ok(r) = run(&p, &map, &DeriveOptions::default()) else { continue };
        let derived = &r.derivation.derived;
        let levels = &r.grounding.levels;
        let base = semantic_falsified_weight(&p, &map, None, derived, levels);
        for (k, cost) in keep_costs(&p, &map, &r).into_iter().enumerate() {
            let c = map.cell_at(k);
            assert_eq!(cost.is_some(), derived.get(c) != map.get(c), "map {i} cell {c}");
            let Some(cost) = cost else { continue };
            let mut back = derived.clone();
            *back.get_mut(c) = *map.get(c);
            let reasoner = Reasoner { program: &p, fused: &map, assumed: &back, evidence: None };
            let breaks = map.positions().any(|d| matches!(reasoner.holds_weighted(&p.rules[4], d), Some((false, _))));
            let expected = if breaks {
                hard += 1;
                KeepCost::Hard
            } else {
                weighed += 1;
                KeepCost::Weight(semantic_falsified_weight(&p, &map, None, &back, levels).saturating_sub(base))
            };
            assert_eq!(cost, expected, "map {i} cell {c}\n{map:?}");
        }
    }
    assert!(weighed > 20 && hard > 5, "weighed {weighed}, hard {hard}");
}

fn office_evidence() -> gridlore::ir::Program {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("rules/office-evidence.rules");
    let text = std::fs::read_to_string(&path).expect("rules");
    let root = gridlore::check::Root { path: Some(path), ..gridlore::check::Root::text("office-evidence.rules", text) };
    gridlore::check::load_roots(&[root], &[]).expect("checks").program
}

/// `rules/office-evidence.rules` on a 9 × 5 mass map: an unknown cell a beam
/// crossed (m(e) = 0.3) becomes empty, a weak lone wall cell (m(o) = 0.4) is
/// cleared, a strong one (m(o) = 0.9) stays; on a categorical map it derives
/// the optimum of `office` and clears no wall.
#[test]
fn the_evidence_program_reads_leans_and_revises_weak_walls() {
    let p = office_evidence();
    let free = Mass::categorical(State::Empty);
    let mut cells = vec![free; 9 * 5];
    let at = |x: usize, y: usize| y * 9 + x;
    cells[at(2, 2)] = Mass::new(0.0, 0.3, 0.0, 0.7);
    cells[at(4, 2)] = Mass::new(0.0, 0.25, 0.4, 0.35);
    cells[at(6, 2)] = Mass::new(0.0, 0.05, 0.9, 0.05);
    let masses = MassMap::from_cells(9, 5, cells).expect("shape");
    let map = masses.map(Mass::categorize);
    let options = DeriveOptions {
        evidence: Some(Arc::new(Evidence::of_masses(&masses))),
        certify: Certify::Rules,
        ..DeriveOptions::default()
    };
    let d = derive(&p, &map, &options).expect("derive");
    let state = |x, y| *d.derived.get(gridlore::map::Cell::new(x, y));
    assert_eq!((state(2, 2), state(4, 2), state(6, 2)), (State::Empty, State::Empty, State::Occupied));
    let named = |n: &str| d.per_rule.iter().find(|r| r.rule == n).expect("rule");
    assert_eq!((named("lean_empty").satisfied, named("speck").instances, named("speck").satisfied), (1, 2, 1));

    let office = check::load("office", gridlore::OFFICE_RULES, &[]).expect("office").program;
    let example = gridlore::format::read_categorical(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/office.map"
    )))
    .expect("example");
    let a = derive(&office, &example, &DeriveOptions::default()).expect("office");
    let b = derive(&p, &example, &DeriveOptions::default()).expect("evidence");
    // The same optimum, and no wall is cleared (the derived maps may differ between tied optima).
    assert_eq!(a.falsified_weight, b.falsified_weight);
    let cleared = example.cells().iter().zip(b.derived.cells()).filter(|(y, d)| y.is_fixed() && y != d).count();
    assert_eq!(cleared, 0);
}
