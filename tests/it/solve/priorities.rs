//! Priority levels (`weight W @ LEVEL`): the derived optimum per level equals
//! lexicographic enumeration of the rule semantics on random tiny maps, OLL
//! level by level equals an independent solver on the scaled objective for
//! every large component of a generated office, and a level outranks any
//! weight below it.

use crate::support::{brute_force_levels, wpm1};
use gridlore::check;
use gridlore::derive::{compile, derive, Certify, DeriveOptions};
use gridlore::generate::rng::Rng;
use gridlore::lower::encode::card::CardEncoding;
use gridlore::map::{CategoricalMap, Grid, State};
use gridlore::solve::components::split;
use gridlore::solve::sat::Backend;
use gridlore::solve::{solve_by_oll, Deadline};

fn program(source: &str) -> gridlore::ir::Program {
    check::load("priorities.rules", source, &[]).expect("rules").program
}

/// The paper's rules with `empty` on level 2 and `wall` on level 1: the weights are
/// those of office.rules, so without the levels a wall (10) would beat free space (5).
const LEVELLED_OFFICE: &str = "\
param wall_len: int = 3
rule default weight 1 {
  then cell(here) is fused(here)
}
rule empty weight 5 @ 2 {
  when count(n in moore(1): fused(n) is empty) >= 37.5%
  then count(n in moore(1): cell(n) is empty) >= 75% and cell(here) is empty
}
rule wall weight 10 @ 1 {
  for some w in lines(wall_len)
  when count(n in w except here: fused(n) is occupied) >= 70%
  then all(n in w: cell(n) is occupied)
}
rule unexplored weight 100 {
  when fused(here) is unknown and all(n in moore(1): fused(n) is unknown)
  then cell(here) is unknown
}
";

fn random_map(rng: &mut Rng) -> CategoricalMap {
    let (w, h) = (rng.range(2, 5) as u32, rng.range(2, 5) as u32);
    let n = (w * h) as usize;
    let mut cells: Vec<State> = (0..n).map(|_| if rng.chance(0.45) { State::Occupied } else { State::Empty }).collect();
    for _ in 0..rng.range(1, 5) {
        let i = rng.range(0, n as u64 - 1) as usize;
        cells[i] = if rng.chance(0.6) { State::Unknown } else { State::Conflict };
    }
    Grid::from_cells(w, h, cells).expect("shape")
}

/// Every solving path (encodings, decomposition, back-ends) gives the
/// lexicographic optimum that enumeration finds, level by level.
#[test]
fn levels_match_lexicographic_enumeration() {
    let p = program(LEVELLED_OFFICE);
    let mut rng = Rng::new(77);
    let mut differs_from_flat = 0;
    for i in 0..200 {
        let map = random_map(&mut rng);
        let expected = brute_force_levels(&p, &map);
        for backend in Backend::all() {
            for decompose in [true, false] {
                let mut o = DeriveOptions { certify: Certify::Rules, ..DeriveOptions::default() };
                o.solve.decompose = decompose;
                o.solve.backend = *backend;
                let d = derive(&p, &map, &o).expect("derive");
                assert!(d.optimal, "map {i}");
                let levels: Vec<u64> = d.levels.iter().map(|l| l.falsified_weight).collect();
                assert_eq!(levels, expected, "map {i} ({backend:?}, decompose {decompose})\n{map:?}");
                assert_eq!(d.levels.iter().map(|l| l.priority).collect::<Vec<_>>(), [2, 1, 0]);
            }
        }
        let flat = crate::support::brute_force_ir(&p, &map);
        let sum: u64 = expected.iter().sum();
        differs_from_flat += usize::from(sum != flat);
    }
    // The levels must matter: on some maps the lexicographic optimum loses more weight in all.
    eprintln!("levels changed the optimum on {differs_from_flat} of 200 maps");
    assert!(differs_from_flat > 5, "levels changed the optimum on {differs_from_flat} maps only");
}

/// A level outranks any weight below it: one weight-1 rule at level 1 beats a
/// weight-1000 rule at level 0 on the same cell, and loses without the level.
#[test]
fn a_higher_level_outranks_any_lower_weight() {
    let rules = |level: &str| {
        format!(
            "rule free weight 1000 {{\n  then cell(here) is empty\n}}\n\
             rule wall weight 1{level} {{\n  then cell(here) is occupied\n}}\n"
        )
    };
    let map = crate::support::map_from_rows(&["...", ".?.", "..."]);
    let levelled = derive(&program(&rules(" @ 1")), &map, &DeriveOptions::default()).expect("derive");
    assert_eq!(levelled.derived.get(gridlore::map::Cell::new(1, 1)), &State::Occupied);
    assert_eq!(
        levelled.levels.iter().map(|l| (l.priority, l.falsified_weight)).collect::<Vec<_>>(),
        [(1, 0), (0, 1000)]
    );
    let flat = derive(&program(&rules("")), &map, &DeriveOptions::default()).expect("derive");
    assert_eq!(flat.derived.get(gridlore::map::Cell::new(1, 1)), &State::Empty);
    assert_eq!(flat.levels.len(), 1);
}

/// Every component of at least 100 variables of an Intel-like generated map
/// under the levelled rules: OLL level by level (each back-end) equals the
/// independent Fu–Malik solver on the scaled weights, which order solutions
/// as the levels do.
#[test]
fn large_components_match_an_independent_solver_on_the_scaled_objective() {
    let map = gridlore::generate::synth::office(300, 300, 3, gridlore::generate::synth::Uncertainty::INTEL_LIKE).fused;
    let p = program(&LEVELLED_OFFICE.replace("wall_len: int = 3", "wall_len: int = 10"));
    let (_, cnf) = compile(&p, &map, CardEncoding::SeqCounter).expect("compile");
    assert_eq!(cnf.levels.len(), 3);
    let comps = split(cnf.n_vars, cnf.hard.iter().map(|c| &c[..]), &cnf.soft);
    let (mut checked, mut several_levels) = (0, 0);
    for c in comps.iter().filter(|c| c.vars.len() >= 100) {
        let independent = wpm1::optimum(&wpm1::Wcnf {
            n_vars: c.vars.len() as u32,
            hard: c.hard.clone(),
            soft: c.soft.iter().map(|(l, w)| (vec![*l], *w)).collect(),
            offset: 0,
        });
        for backend in Backend::all() {
            let Ok(out) = solve_by_oll(c, &cnf.levels, &Deadline::NONE, *backend) else { panic!("infeasible") };
            assert_eq!((out.cost, out.lower_bound), (independent, independent), "{} variables", c.vars.len());
        }
        checked += 1;
        // Components that lose weight on two levels or more exercise the fixing of a level.
        several_levels += usize::from(cnf.levels.split(independent).iter().filter(|w| **w > 0).count() >= 2);
    }
    eprintln!("{checked} components of ≥ 100 variables agree, {several_levels} lose weight on several levels");
    assert!(checked > 5 && several_levels > 2, "{checked} large components, {several_levels} on several levels");
}

/// Levels whose scales multiply beyond 64 bits are a grounding error naming
/// the level and its rules, never a wrapped weight.
#[test]
fn levels_that_overflow_are_an_error_naming_the_rules() {
    let big = 1u64 << 40;
    let p = program(&format!(
        "rule a weight {big} {{\n  then cell(here) is empty\n}}\n\
         rule b weight {big} @ 1 {{\n  then cell(here) is occupied\n}}\n"
    ));
    let map = crate::support::map_from_rows(&["?.?", ".?.", "?.?"]);
    let err = derive(&p, &map, &DeriveOptions::default()).expect_err("overflows");
    let text = err.to_string();
    assert!(text.contains("@1") && text.contains("`b`"), "{text}");
}

/// Random components of 6..12 variables, 2 or 3 levels: OLL level by level on
/// every back-end equals enumeration of the scaled objective, proven.
#[test]
fn random_components_match_enumeration_level_by_level() {
    use gridlore::cnf::Levels;
    use gridlore::solve::components::Component;
    use rustsat::types::{Lit, Var};
    let mut rng = Rng::new(2024);
    let lit = |rng: &mut Rng, n: u64| {
        let v = Var::new(rng.range(0, n - 1) as u32);
        if rng.chance(0.5) {
            v.pos_lit()
        } else {
            v.neg_lit()
        }
    };
    let mut solved = 0;
    for i in 0..1500 {
        let n = rng.range(6, 12);
        let hard: Vec<Vec<Lit>> =
            (0..rng.range(2, 14)).map(|_| (0..rng.range(2, 3)).map(|_| lit(&mut rng, n)).collect()).collect();
        let n_levels = rng.range(2, 3) as usize;
        let raw: Vec<(Lit, u64, i64)> = (0..rng.range(3, 14))
            .map(|_| (lit(&mut rng, n), rng.range(1, 4), rng.range(0, n_levels as u64 - 1) as i64))
            .collect();
        let totals = (0..n_levels as i64).map(|p| (p, raw.iter().filter(|s| s.2 == p).map(|s| s.1).sum())).collect();
        let Ok(levels) = Levels::of(totals, u64::MAX - 1) else { panic!("small weights overflow") };
        let mut soft: Vec<(Lit, u64)> = Vec::new();
        for (l, w, p) in &raw {
            let scaled = w * levels.scale_of(*p);
            match soft.iter_mut().find(|(m, _)| m == l) {
                Some(entry) => entry.1 += scaled,
                None => soft.push((*l, scaled)),
            }
        }
        soft.sort();
        let c = Component { vars: (0..n as u32).collect(), hard, soft };
        let expected = gridlore::solve::exhaustive::solve(&c).map(|(_, cost)| cost);
        for backend in Backend::all() {
            let out = solve_by_oll(&c, &levels, &Deadline::NONE, *backend);
            match (expected, out) {
                (None, Err(_)) => {}
                (Some(cost), Ok(out)) => {
                    assert_eq!((out.cost, out.lower_bound), (cost, cost), "component {i} ({backend:?}): {c:?}");
                    solved += 1;
                }
                (e, o) => panic!("component {i} ({backend:?}): enumeration {e:?}, OLL feasible {}", o.is_ok()),
            }
        }
    }
    assert!(solved > 1000, "only {solved} feasible components");
}
