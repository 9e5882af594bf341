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

/// A random `w × h` mass map (each cell categorical e or o with chance
/// `categorical`), derived with its masses and checked against brute force;
/// `None` when it has too many uncertain cells for brute force.
fn derive_checked(
    p: &gridlore::ir::Program,
    rng: &mut Rng,
    (w, h): (u32, u32),
    categorical: f64,
) -> Option<(MassMap, gridlore::map::CategoricalMap, gridlore::derive::Derivation)> {
    let masses: Vec<Mass> = (0..w * h)
        .map(|_| {
            if rng.chance(categorical) {
                Mass::categorical(if rng.chance(0.5) { State::Empty } else { State::Occupied })
            } else {
                random_mass(rng)
            }
        })
        .collect();
    let masses = MassMap::from_cells(w, h, masses).expect("shape");
    let fused = masses.map(Mass::categorize);
    if fused.cells().iter().filter(|s| s.is_uncertain()).count() > 4 {
        return None;
    }
    let evidence = Evidence::of_masses(&masses);
    let options = DeriveOptions {
        evidence: Some(Arc::new(evidence.clone())),
        certify: Certify::Rules,
        ..DeriveOptions::default()
    };
    let d = derive(p, &fused, &options).expect("derive");
    assert!(d.optimal);
    assert_eq!(vec![d.falsified_weight], brute_force_with(p, &fused, Some(&evidence)), "{masses:?}");
    Some((masses, fused, d))
}

#[test]
fn mass_guards_match_brute_force_on_random_mass_maps() {
    let p = program(MASS_RULES);
    let mut rng = Rng::new(16);
    let mut fired = [0usize; 4];
    for _ in 0..250 {
        let (w, h) = (rng.range(2, 4) as u32, rng.range(2, 4) as u32);
        let Some((_, _, d)) = derive_checked(&p, &mut rng, (w, h), 0.6) else { continue };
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

const WEIGHT_RULES: &str = "\
rule keep weight 2 {
  then cell(here) is fused(here)
}
rule by_mass weight 7 * mass(here, occupied) + 2 * plausibility(here + (1, 0), empty) {
  at unknown
  then cell(here) is occupied
}
rule by_belief weight (30 * belief(here, empty) - 3) / 2 {
  at uncertain
  when mass(here, empty) >= 10%
  then count(n in vonneumann(1): cell(n) is empty) >= 2
}
";

/// The weight of `by_mass` and `by_belief` at a cell, computed here from the
/// masses in units of 1/10000, apart from the library's arithmetic.
fn expected_weights(masses: &MassMap, x: u32, y: u32) -> (i64, Option<i64>) {
    let units = |m: f64| (m * 10_000.0).round() as i64;
    let at = |x: u32, y: u32| masses.get(gridlore::map::Cell::new(x, y)).0.map(units);
    let [_, empty, occupied, _] = at(x, y);
    // Off the grid: the vacuous mass function, plausibility 1.
    let right = if x + 1 < masses.width() { at(x + 1, y)[1] + at(x + 1, y)[3] } else { 10_000 };
    let round = |v: i64| (v + 5_000).div_euclid(10_000);
    let by_mass = round(7 * occupied + 2 * right);
    // (30 m - 3) / 2 at 1/10000: the division truncates toward zero there.
    let by_belief = (empty >= 1_000).then(|| round((30 * empty - 3 * 10_000) / 2));
    (by_mass, by_belief)
}

#[test]
fn mass_scaled_weights_match_brute_force_and_hand_arithmetic() {
    let p = program(WEIGHT_RULES);
    let mut rng = Rng::new(21);
    let (mut dropped_seen, mut kept_seen) = (0, 0);
    for i in 0..250 {
        let (w, h) = (rng.range(2, 4) as u32, rng.range(1, 3) as u32);
        let Some((masses, fused, d)) = derive_checked(&p, &mut rng, (w, h), 0.4) else { continue };
        // Every instance's weight, satisfied or not, adds up to the hand-computed total.
        let uncertain = fused.cells().iter().filter(|s| s.is_uncertain()).count() as u64;
        let (mut total, mut dropped) = (2 * uncertain, [0usize; 2]);
        for (x, y) in (0..h).flat_map(|y| (0..w).map(move |x| (x, y))) {
            let state = *fused.get(gridlore::map::Cell::new(x, y));
            let (a, b) = expected_weights(&masses, x, y);
            if state == State::Unknown {
                if a >= 1 {
                    total += a as u64
                } else {
                    dropped[0] += 1
                }
            }
            if let (true, Some(b)) = (state.is_uncertain(), b) {
                if b >= 1 {
                    total += b as u64
                } else {
                    dropped[1] += 1
                }
            }
        }
        assert_eq!(d.satisfied_weight + d.falsified_weight, total, "map {i}\n{masses:?}");
        assert_eq!([d.per_rule[1].dropped, d.per_rule[2].dropped], dropped, "map {i}\n{masses:?}");
        dropped_seen += dropped.iter().sum::<usize>();
        kept_seen += d.per_rule[1].instances + d.per_rule[2].instances;
    }
    assert!(dropped_seen > 10 && kept_seen > 50, "dropped {dropped_seen}, kept {kept_seen}");
}
