//! The exported WCNF has the optimum of the rules: on random tiny maps it
//! equals brute-force enumeration of the rule semantics (no CNF), for the
//! office and the furniture programs; on random maps up to 50 × 50, `solve`
//! equals an independent exact solve of the exported file.

use crate::support;

use gridlore::check;
use gridlore::derive::{compile, derive, DeriveOptions};
use gridlore::format::wcnf::{write_wcnf, Names, WcnfFormat};
use gridlore::generate::rng::Rng;
use gridlore::ir::Program;
use gridlore::map::{CategoricalMap, Grid, State};
use support::{brute_force_ir, wpm1};

fn program(source: &str, overrides: &[(&str, String)]) -> Program {
    let overrides: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.clone())).collect();
    check::load("test.rules", source, &overrides).expect("rules check").program
}

fn furniture() -> &'static str {
    include_str!("../../../rules/furniture.rules")
}

/// The WCNF text of a program over a map, as `gridlore compile` writes it.
fn wcnf_text(p: &Program, map: &CategoricalMap) -> String {
    let (g, cnf) = compile(p, map, Default::default()).expect("compile");
    let mut out = Vec::new();
    write_wcnf(&mut out, p, &g, &cnf, WcnfFormat::Wcnf, Names::Comments).expect("write");
    String::from_utf8(out).expect("utf-8")
}

fn random_map(rng: &mut Rng, w: u32, h: u32, uncertain: u64, p_occupied: f64) -> CategoricalMap {
    let n = (w * h) as usize;
    let mut cells: Vec<State> =
        (0..n).map(|_| if rng.chance(p_occupied) { State::Occupied } else { State::Empty }).collect();
    for _ in 0..uncertain {
        let i = rng.range(0, n as u64 - 1) as usize;
        cells[i] = if rng.chance(0.5) { State::Unknown } else { State::Conflict };
    }
    Grid::from_cells(w, h, cells).expect("shape")
}

fn check_tiny(source: &str, params: impl Fn(&mut Rng) -> Vec<(&'static str, String)>, seed: u64, maps: usize) {
    let mut rng = Rng::new(seed);
    for i in 0..maps {
        let (w, h) = (rng.range(2, 6) as u32, rng.range(2, 6) as u32);
        let uncertain = rng.range(1, 7);
        let map = random_map(&mut rng, w, h, uncertain, 0.45);
        let p = program(source, &params(&mut rng));
        let expected = brute_force_ir(&p, &map);
        let from_file = wpm1::optimum(&wpm1::parse(&wcnf_text(&p, &map)));
        assert_eq!(
            from_file,
            expected,
            "map {i}: WCNF optimum vs enumeration\n{}",
            gridlore::format::to_text_map(&map)
        );
        let d = derive(&p, &map, &DeriveOptions::default()).expect("derive");
        assert_eq!(d.falsified_weight, expected, "map {i}: solve vs enumeration");
    }
}

#[test]
fn office_wcnf_matches_enumeration() {
    check_tiny(
        gridlore::OFFICE_RULES,
        |rng| {
            vec![
                ("w_default", rng.range(1, 9).to_string()),
                ("w_empty", rng.range(1, 20).to_string()),
                ("w_wall", rng.range(1, 20).to_string()),
                ("w_unexplored", rng.range(1, 100).to_string()),
                ("wall_len", rng.range(2, 5).to_string()),
            ]
        },
        11,
        500,
    );
}

#[test]
fn furniture_wcnf_matches_enumeration() {
    check_tiny(
        furniture(),
        |rng| {
            vec![
                ("w_default", rng.range(1, 9).to_string()),
                ("w_empty", rng.range(1, 20).to_string()),
                ("w_leg", rng.range(1, 30).to_string()),
                ("w_desk", rng.range(1, 20).to_string()),
                ("desk_w", rng.range(2, 3).to_string()),
                ("desk_h", rng.range(1, 3).to_string()),
                ("leg_free", format!("{}%", rng.range(0, 100))),
                ("desk_ratio", format!("{}%", rng.range(30, 100))),
            ]
        },
        12,
        1000,
    );
}

#[test]
fn solve_matches_an_independent_solve_of_the_wcnf_on_maps_up_to_50_by_50() {
    let mut rng = Rng::new(13);
    for i in 0..12 {
        let (w, h) = (rng.range(10, 50) as u32, rng.range(10, 50) as u32);
        let cells = (w * h) as u64;
        let share = rng.range(10, 40);
        let map = random_map(&mut rng, w, h, cells * share / 100, 0.3);
        let p = program(gridlore::OFFICE_RULES, &[("wall_len", rng.range(3, 8).to_string())]);
        let d = derive(&p, &map, &DeriveOptions::default()).expect("derive");
        assert!(d.optimal);
        let independent = wpm1::optimum(&wpm1::parse(&wcnf_text(&p, &map)));
        assert_eq!(d.falsified_weight, independent, "map {i} ({w} × {h})");
    }
}
