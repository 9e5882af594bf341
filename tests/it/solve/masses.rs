//! Mass tests in rules (`mass`, `belief`, `plausibility`): on random tiny mass
//! maps the optimum equals brute-force enumeration of the rule semantics with
//! the same quantised masses; on categorical maps a mass test is a state test.

use crate::support::{brute_force_levels, brute_force_with};
use gridlore::check;
use gridlore::derive::{derive, Certify, DeriveOptions};
use gridlore::generate::rng::Rng;
use gridlore::map::evidence::Evidence;
use gridlore::map::{Grid, Mass, MassMap, State};
use std::sync::Arc;

fn program(source: &str) -> gridlore::ir::Program {
    check::load("masses.rules", source, &[]).expect("rules").program
}

const MASS_RULES: &str = "\
param lean: ratio = 15%
rule keep weight 2 {
  then cell(here) is fused(here)
}
rule lean_empty weight 3 {
  at unknown
  when belief(here, empty) >= lean and mass(here, occupied) <= 25%
  then cell(here) is empty
}
rule lean_wall weight 4 {
  when plausibility(here, occupied) > 1/2 and mass(here + (1, 0), occupied) >= 0.4
  then cell(here) is occupied and cell(here + (1, 0)) is occupied
}
rule larger weight 2 {
  at unknown
  when mass(here, empty) > mass(here, occupied) and plausibility(here + (0, 1), occupied) >= belief(here, empty)
  then cell(here) is empty
}
rule doubt weight 1 {
  at conflict
  when mass(here, conflict) <= 45%
  then count(n in vonneumann(1): cell(n) is empty) >= 2
}
";

/// A random mass function on a grid of 1/20 steps (so that thresholds are met exactly at times).
fn random_mass(rng: &mut Rng) -> Mass {
    let mut parts = [0u64; 4];
    for _ in 0..20 {
        parts[rng.range(0, 3) as usize] += 1;
    }
    let m = |i: usize| parts[i] as f64 / 20.0;
    Mass::new(m(0), m(1), m(2), m(3))
}

#[test]
fn mass_guards_match_brute_force_on_random_mass_maps() {
    let p = program(MASS_RULES);
    let mut rng = Rng::new(16);
    let mut fired = [0usize; 4];
    for i in 0..250 {
        let (w, h) = (rng.range(2, 4) as u32, rng.range(2, 4) as u32);
        let n = (w * h) as usize;
        let masses: Vec<Mass> = (0..n)
            .map(|_| {
                if rng.chance(0.6) {
                    Mass::categorical(if rng.chance(0.5) { State::Empty } else { State::Occupied })
                } else {
                    random_mass(&mut rng)
                }
            })
            .collect();
        let masses = MassMap::from_cells(w, h, masses).expect("shape");
        let fused = masses.map(Mass::categorize);
        if fused.cells().iter().filter(|s| s.is_uncertain()).count() > 4 {
            continue;
        }
        let evidence = Evidence::of_masses(&masses);
        let options = DeriveOptions {
            evidence: Some(Arc::new(evidence.clone())),
            certify: Certify::Rules,
            ..DeriveOptions::default()
        };
        let d = derive(&p, &fused, &options).expect("derive");
        assert!(d.optimal);
        assert_eq!(vec![d.falsified_weight], brute_force_with(&p, &fused, Some(&evidence)), "map {i}\n{masses:?}");
        for (k, rule) in [1, 2, 3, 4].into_iter().enumerate() {
            fired[k] += usize::from(d.per_rule[rule].instances > 0);
        }
    }
    assert!(fired.iter().all(|f| *f > 5), "instances per mass rule: {fired:?}");
}

/// On a categorical map every cell's mass is 1 on its state: `mass(here, S) >= 100%`
/// is `fused(here) is S`, and the two programs derive the same optimum.
#[test]
fn on_a_categorical_map_a_mass_test_is_a_state_test() {
    let by_mass = program(
        "rule r weight 3 {\n  when mass(here, unknown) >= 100% and plausibility(here + (0, 1), empty) > 0%\n  \
         then cell(here) is empty\n}\nrule keep weight 2 {\n  then cell(here) is fused(here)\n}\n",
    );
    let by_state = program(
        "rule r weight 3 {\n  when fused(here) is unknown and fused(here + (0, 1)) is {empty, unknown}\n  \
         then cell(here) is empty\n}\nrule keep weight 2 {\n  then cell(here) is fused(here)\n}\n",
    );
    let mut rng = Rng::new(5);
    let mut fired = 0;
    for _ in 0..200 {
        let (w, h) = (rng.range(2, 4) as u32, rng.range(2, 4) as u32);
        let cells: Vec<State> = (0..w * h).map(|_| State::ALL[rng.range(0, 3) as usize]).collect();
        let map = Grid::from_cells(w, h, cells).expect("shape");
        if map.cells().iter().filter(|s| s.is_uncertain()).count() > 5 {
            continue;
        }
        let a = derive(&by_mass, &map, &DeriveOptions::default()).expect("derive");
        let b = derive(&by_state, &map, &DeriveOptions::default()).expect("derive");
        assert_eq!(a.falsified_weight, b.falsified_weight, "{map:?}");
        assert_eq!(a.per_rule[0].instances, b.per_rule[0].instances, "{map:?}");
        assert_eq!(vec![a.falsified_weight], brute_force_levels(&by_mass, &map));
        fired += usize::from(a.per_rule[0].instances > 0);
    }
    assert!(fired > 10, "the mass rule fired on {fired} maps");
}

/// Masses are quantised to 1/10000 on input: 0.29995 is 3000 units and meets
/// `>= 30%`, 0.29994 is 2999 and does not.
#[test]
fn masses_are_compared_after_rounding_to_ten_thousandths() {
    let p =
        program("rule r weight 1 {\n  at unknown\n  when mass(here, empty) >= 30%\n  then cell(here) is empty\n}\n");
    for (m_e, instances) in [(0.29995, 1), (0.29994, 0), (0.3, 1)] {
        let masses = MassMap::from_cells(1, 1, vec![Mass::new(0.0, m_e, 0.0, 1.0 - m_e)]).expect("shape");
        let fused = masses.map(Mass::categorize);
        let options =
            DeriveOptions { evidence: Some(Arc::new(Evidence::of_masses(&masses))), ..DeriveOptions::default() };
        let d = derive(&p, &fused, &options).expect("derive");
        assert_eq!(d.per_rule[0].instances, instances, "m(e) = {m_e}");
    }
}
