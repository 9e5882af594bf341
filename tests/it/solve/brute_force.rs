//! The compiled optimum equals the optimum of the rule semantics found by
//! enumeration, on many random tiny maps with random weights.

use crate::support;

use gridlore::derive::{derive, DeriveOptions};
use gridlore::explain::reasons::Reasoner;
use gridlore::generate::rng::Rng;
use gridlore::lower::encode::card::CardEncoding;
use gridlore::map::{CategoricalMap, Grid, State};
use support::office::{brute_force_optimum, falsified_weight, office_program, OfficeParams};

/// A random map of at most 6 × 6 cells with 1..=max_uncertain uncertain cells, office-like
/// enough that every rule has instances somewhere.
fn random_map(rng: &mut Rng, max_uncertain: u64) -> CategoricalMap {
    let w = rng.range(2, 6) as u32;
    let h = rng.range(2, 6) as u32;
    let n = (w * h) as usize;
    let mut cells: Vec<State> = (0..n).map(|_| if rng.chance(0.35) { State::Occupied } else { State::Empty }).collect();
    let uncertain = rng.range(1, max_uncertain.min(n as u64));
    for _ in 0..uncertain {
        let i = rng.range(0, n as u64 - 1) as usize;
        cells[i] = if rng.chance(0.5) { State::Unknown } else { State::Conflict };
    }
    Grid::from_cells(w, h, cells).expect("shape")
}

fn random_params(rng: &mut Rng) -> OfficeParams {
    let ratios = [(1, 2), (7, 10), (1, 1), (3, 8)];
    OfficeParams {
        w_default: rng.range(1, 20),
        w_empty: rng.range(1, 20),
        w_wall: rng.range(1, 20),
        w_unexplored: rng.range(1, 100),
        wall_len: rng.range(2, 5) as u32,
        wall_ratio: ratios[rng.range(0, 3) as usize],
    }
}

/// Decomposed (tiny components enumerated), monolithic (everything through OLL),
/// and with the totalizer instead of the sequential counter.
fn variants() -> Vec<DeriveOptions> {
    let mut monolithic = DeriveOptions::default();
    monolithic.solve.decompose = false;
    let mut totalizer = monolithic.clone();
    totalizer.encoding = CardEncoding::Totalizer;
    vec![DeriveOptions::default(), monolithic, totalizer]
}

fn check_many(seed: u64, maps: usize, max_uncertain: u64) {
    let mut rng = Rng::new(seed);
    for i in 0..maps {
        let map = random_map(&mut rng, max_uncertain);
        let p = random_params(&mut rng);
        let expected = brute_force_optimum(&map, &p);
        for options in variants() {
            let d = derive(&office_program(&p), &map, &options).expect("derive");
            assert!(d.optimal, "map {i} not proven optimal with {options:?}");
            assert_eq!(d.falsified_weight, expected, "map {i}: {map:?} {p:?} {options:?}");
            // The derived map itself attains the optimum under the independent semantics.
            assert_eq!(falsified_weight(&map, &d.derived, &p), expected, "map {i}: derived map is not optimal");
        }
    }
}

/// The explainer's direct reading of the IR agrees with the ground formulas on
/// every instance, and finds exactly the instances grounding made.
#[test]
fn explanations_agree_with_formulas() {
    let mut rng = Rng::new(3);
    for _ in 0..300 {
        let map = random_map(&mut rng, 12);
        let p = random_params(&mut rng);
        let program = office_program(&p);
        let r = gridlore::derive::run(&program, &map, &DeriveOptions::default()).expect("derive");
        let reasoner = Reasoner { program: &program, fused: &map, assumed: &r.derivation.derived, evidence: None };
        let value = |l: rustsat::types::Lit| r.model[l.var().idx()] != l.is_neg();
        let mut judged = 0;
        for c in map.positions() {
            for (ri, rule) in program.rules.iter().enumerate() {
                let inst = r.grounding.instances.iter().find(|i| i.cell == c && i.rule == ri as u32);
                match (reasoner.judge(rule, c), inst) {
                    (Some(j), Some(i)) => {
                        assert_eq!(j.satisfied, r.grounding.formulas.eval(i.body, &value), "{} at {c}", rule.name);
                        judged += 1;
                    }
                    (None, None) => {}
                    (j, i) => panic!("{} at {c}: judged {j:?}, grounded {i:?}", rule.name),
                }
            }
        }
        assert_eq!(judged, r.grounding.instances.len());
    }
}

#[test]
fn office_rules_match_brute_force_on_small_maps() {
    check_many(1, 1000, 7);
}

#[test]
fn office_rules_match_brute_force_up_to_ten_uncertain_cells() {
    check_many(2, 40, 10);
}
