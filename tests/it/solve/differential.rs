//! Differential tests of the exact solver: every way gridlore can solve a map
//! (sequential counter or totalizer, decomposed or monolithic, each SAT
//! back-end) must find the same optimum as an independent solver (weighted
//! Fu–Malik, `support::wpm1`) on the exported WCNF and, where the map is small
//! enough, as enumeration of the rule
//! semantics. Every disagreement fails with the map printed.
//!
//! `GRIDLORE_DIFF_MAPS` sets how many random maps (default 400, as CI runs it;
//! 10,000 took 563 s, all agreeing, 6 of them beyond the independent solver's 20 s).

use crate::support;

use gridlore::check;
use gridlore::derive::{compile, derive, Certify, DeriveOptions};
use gridlore::format::wcnf::read_wcnf;
use gridlore::format::wcnf::{write_wcnf, Names, WcnfFormat};
use gridlore::generate::rng::Rng;
use gridlore::ir::Program;
use gridlore::lower::encode::card::CardEncoding;
use gridlore::map::{CategoricalMap, Grid, State};
use gridlore::solve::components::{split, Component};
use gridlore::solve::sat::Backend;
use gridlore::solve::{solve, solve_by_oll, Deadline, SolveOptions};
use std::time::Duration;
use support::{brute_force_ir, map_from_rows, wpm1};

fn office(overrides: &[(&str, String)]) -> Program {
    let overrides: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.clone())).collect();
    check::load("office.rules", gridlore::OFFICE_RULES, &overrides).expect("rules check").program
}

fn wcnf_text(p: &Program, map: &CategoricalMap, encoding: CardEncoding) -> String {
    let (g, cnf) = compile(p, map, encoding).expect("compile");
    let mut out = Vec::new();
    write_wcnf(&mut out, p, &g, &cnf, WcnfFormat::Wcnf, Names::None).expect("write");
    String::from_utf8(out).expect("utf-8")
}

/// Every solving path gridlore has.
fn variants() -> Vec<DeriveOptions> {
    let mut all = Vec::new();
    for backend in Backend::all() {
        for encoding in [CardEncoding::SeqCounter, CardEncoding::Totalizer] {
            for decompose in [true, false] {
                let mut o = DeriveOptions { encoding, certify: Certify::Rules, ..DeriveOptions::default() };
                o.solve.decompose = decompose;
                o.solve.backend = *backend;
                all.push(o);
            }
        }
    }
    all
}

/// The optimum of `p` over `map` by every path; panics on any disagreement.
fn agreed_optimum(p: &Program, map: &CategoricalMap, what: &str) -> u64 {
    agreed_optimum_within(p, map, what, None).0
}

/// [`agreed_optimum`], and whether the independent solver answered within `limit`
/// (when it did not, the eight paths must still agree with each other).
fn agreed_optimum_within(p: &Program, map: &CategoricalMap, what: &str, limit: Option<Duration>) -> (u64, bool) {
    let text = gridlore::format::to_text_map(map);
    let reference = wpm1::optimum_within(&wpm1::parse(&wcnf_text(p, map, CardEncoding::SeqCounter)), limit);
    let checked = reference.is_some();
    if let Some(independent) = reference {
        let totalizer_file = wpm1::optimum_within(&wpm1::parse(&wcnf_text(p, map, CardEncoding::Totalizer)), limit);
        if let Some(t) = totalizer_file {
            assert_eq!(independent, t, "{what}: the two encodings' WCNF optima differ\n{text}");
        }
    }
    let mut independent = reference;
    for o in variants() {
        let d = derive(p, map, &o).unwrap_or_else(|e| panic!("{what}: {e:?}\n{text}"));
        let how = format!("{:?}, decompose {}, {}", o.encoding, o.solve.decompose, o.solve.backend.name());
        assert!(d.optimal, "{what}: not proven optimal with {how}\n{text}");
        assert_eq!(d.lower_bound, d.falsified_weight, "{what}: bound vs cost with {how}\n{text}");
        let expected = *independent.get_or_insert(d.falsified_weight);
        assert_eq!(d.falsified_weight, expected, "{what}: {how} vs the independent solver and the other paths\n{text}");
    }
    (independent.expect("at least one path"), checked)
}

/// A random map of 3-8 rows and 8-20 columns, built row by row from the kinds
/// that broke the solver before: walls with gaps, long rows of conflicts or
/// unknowns next to walls, floor, and noise.
fn random_map(rng: &mut Rng) -> CategoricalMap {
    let (w, h) = (rng.range(8, 20) as usize, rng.range(3, 8) as usize);
    let mut cells = Vec::with_capacity(w * h);
    for _ in 0..h {
        let kind = rng.range(0, 4);
        for _ in 0..w {
            let (o, e, u) = match kind {
                0 => (0.75, 0.0, 0.15),  // a wall with gaps
                1 => (0.05, 0.05, 0.45), // mostly uncertain
                2 => (0.02, 0.9, 0.05),  // floor
                3 => (0.3, 0.3, 0.2),    // noise
                _ => (0.0, 0.0, 1.0),    // unseen
            };
            let r = rng.unit();
            cells.push(if r < o {
                State::Occupied
            } else if r < o + e {
                State::Empty
            } else if r < o + e + u {
                State::Unknown
            } else {
                State::Conflict
            });
        }
    }
    Grid::from_cells(w as u32, h as u32, cells).expect("shape")
}

fn random_office(rng: &mut Rng, width: u32) -> Program {
    let ratios = ["50%", "60%", "70%", "80%", "100%"];
    office(&[
        ("w_default", rng.range(1, 9).to_string()),
        ("w_empty", rng.range(1, 20).to_string()),
        ("w_wall", rng.range(1, 30).to_string()),
        ("w_unexplored", rng.range(1, 100).to_string()),
        ("wall_len", rng.range(2, width.min(23) as u64).to_string()),
        ("wall_ratio", ratios[rng.range(0, 4) as usize].to_string()),
    ])
}

#[test]
fn every_solving_path_agrees_on_random_maps() {
    let maps: usize = std::env::var("GRIDLORE_DIFF_MAPS").ok().and_then(|v| v.parse().ok()).unwrap_or(400);
    let mut rng = Rng::new(23);
    let (mut enumerated, mut unchecked) = (0, 0);
    for i in 0..maps {
        let mut map = random_map(&mut rng);
        if i % 3 == 0 {
            // Every third map keeps only a few uncertain cells, so that enumeration can judge it too.
            let keep = rng.range(1, 6) as usize;
            let mut seen = 0;
            for c in map.cells_mut() {
                if c.is_uncertain() {
                    seen += 1;
                    if seen > keep {
                        *c = if rng.chance(0.5) { State::Occupied } else { State::Empty };
                    }
                }
            }
        }
        let p = random_office(&mut rng, map.width());
        let (optimum, checked) = agreed_optimum_within(&p, &map, &format!("map {i}"), Some(Duration::from_secs(20)));
        unchecked += usize::from(!checked);
        let uncertain = map.cells().iter().filter(|s| s.is_uncertain()).count();
        if uncertain <= 6 {
            enumerated += 1;
            assert_eq!(
                brute_force_ir(&p, &map),
                optimum,
                "map {i}: enumeration of the rule semantics\n{}",
                gridlore::format::to_text_map(&map)
            );
        }
    }
    eprintln!(
        "{maps} random maps agree on every path; {enumerated} of them also by enumeration; \
         {unchecked} beyond the independent solver's 20 s (the eight paths still agree there)"
    );
}

/// The maps of the wrong-optimum reports, with the optima RC2, UWrMaxSAT and an
/// independent implementation of the semantics found.
#[test]
fn reported_wrong_optima_are_right_now() {
    let cases: [(&[&str], u64); 3] = [
        (&["####??###??###?#", "...?????????...?", "................"], 58),
        (&["#?##??#?##?.", "??????????.?", "...........?"], 59),
        (
            &[
                "##!#!#!##!##!##!##!#!###!!###!!#!##!#!#!!##!##",
                "!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!",
                "!.............................................",
            ],
            229,
        ),
    ];
    for (rows, optimum) in cases {
        let map = map_from_rows(rows);
        assert_eq!(agreed_optimum(&office(&[]), &map, &rows.join("/")), optimum, "{rows:?}");
    }
}

fn regression_wcnf(name: &str) -> String {
    let path = format!("{}/tests/regressions/wcnf/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).expect("regression file")
}

/// The shrunk OLL reproducers: solved on the file by `solve` (every back-end,
/// with and without decomposition) and by the independent WPM1 solver.
#[test]
fn oll_lost_weight_reproducers() {
    for (name, optimum) in [("oll-lost-weight.wcnf", 36), ("oll-lost-weight-component.wcnf", 121)] {
        let text = regression_wcnf(name);
        assert_eq!(wpm1::optimum(&wpm1::parse(&text)), optimum, "{name}: WPM1");
        let (cnf, _) = read_wcnf(&text).expect("reads");
        for backend in Backend::all() {
            for decompose in [true, false] {
                let options = SolveOptions { decompose, backend: *backend, ..SolveOptions::default() };
                let sol = solve(&cnf, &vec![false; cnf.n_vars as usize], &options).expect("solves");
                assert!(sol.optimal, "{name} with {backend:?}, decompose {decompose}");
                assert_eq!((sol.cost, sol.lower_bound), (optimum, optimum), "{name} with {backend:?}");
            }
        }
    }
}

/// A component (already numbered densely) as the independent solver's instance.
fn as_wpm1(c: &Component) -> wpm1::Wcnf {
    wpm1::Wcnf {
        n_vars: c.vars.len() as u32,
        hard: c.hard.clone(),
        soft: c.soft.iter().map(|(l, w)| (vec![*l], *w)).collect(),
        offset: 0,
    }
}

/// Every component of at least 100 variables of the Intel-like generated map
/// at the window lengths of the published tables: OLL on each back-end equals
/// the WPM1 solver, with a matching bound.
#[test]
fn large_real_components_match_an_independent_solver() {
    let map = gridlore::generate::synth::office(569, 567, 1, gridlore::generate::synth::Uncertainty::INTEL_LIKE).fused;
    let mut checked = 0;
    for wall_len in [6, 10, 15, 19, 23] {
        let p = office(&[("wall_len", wall_len.to_string())]);
        let (_, cnf) = compile(&p, &map, CardEncoding::SeqCounter).expect("compile");
        let comps = split(cnf.n_vars, cnf.hard.iter().map(|c| &c[..]), &cnf.soft);
        for c in comps.iter().filter(|c| c.vars.len() >= 100) {
            let independent = wpm1::optimum(&as_wpm1(c));
            for backend in Backend::all() {
                let Ok(out) = solve_by_oll(c, &Default::default(), &Deadline::NONE, *backend) else {
                    panic!("infeasible")
                };
                assert_eq!(
                    (out.cost, out.lower_bound),
                    (independent, independent),
                    "wall_len {wall_len}: component of {} variables with {backend:?}",
                    c.vars.len()
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 50, "only {checked} large components");
    eprintln!("{checked} components of ≥ 100 variables agree");
}

/// Weights near the top of the 64-bit range, whose sums just fit: the optimum
/// still equals enumeration (no wrapped arithmetic anywhere on the way).
#[test]
fn weights_at_the_edge_of_64_bits() {
    let mut rng = Rng::new(64);
    for i in 0..40 {
        let (w, h) = (rng.range(3, 5) as u32, rng.range(2, 4) as u32);
        let mut cells: Vec<State> =
            (0..w * h).map(|_| if rng.chance(0.4) { State::Occupied } else { State::Empty }).collect();
        for _ in 0..rng.range(1, 4) {
            let c = rng.range(0, (w * h) as u64 - 1) as usize;
            cells[c] = if rng.chance(0.5) { State::Unknown } else { State::Conflict };
        }
        let map = Grid::from_cells(w, h, cells).expect("shape");
        // Instances stand only at the ≤ 4 uncertain cells, ≤ 4 each: 16 · 2^58 stays below 2^64.
        let big = |rng: &mut Rng| ((1u64 << 58) - rng.range(0, 1000)).to_string();
        let p = office(&[
            ("w_default", big(&mut rng)),
            ("w_empty", big(&mut rng)),
            ("w_wall", big(&mut rng)),
            ("w_unexplored", big(&mut rng)),
            ("wall_len", "3".into()),
        ]);
        let optimum = agreed_optimum(&p, &map, &format!("map {i}"));
        assert_eq!(brute_force_ir(&p, &map), optimum, "map {i}\n{}", gridlore::format::to_text_map(&map));
    }
}

/// The benchmark of the wrong-optimum issue: every component of a generated
/// 1000² office map (wall_len 6 and 23) solved by OLL and, within a budget
/// per component, by the independent solver; the costs must agree, and the
/// sum over the components plus the offset must be `derive`'s proven optimum.
/// Minutes of work, so not part of `cargo test`: run it with
/// `cargo test --release --test it solve::differential::thousand -- --ignored --nocapture`.
#[test]
#[ignore]
fn thousand_square_map_per_component_benchmark() {
    let map =
        gridlore::generate::synth::office(1000, 1000, 1, gridlore::generate::synth::Uncertainty::INTEL_LIKE).fused;
    for wall_len in [6, 23] {
        let p = office(&[("wall_len", wall_len.to_string())]);
        let (_, cnf) = compile(&p, &map, CardEncoding::SeqCounter).expect("compile");
        let comps = split(cnf.n_vars, cnf.hard.iter().map(|c| &c[..]), &cnf.soft);
        let (mut ours_total, mut checked, mut unchecked, mut largest) = (0u64, 0usize, 0usize, 0usize);
        let (mut ours_s, mut independent_s) = (0.0f64, 0.0f64);
        for c in &comps {
            let t = std::time::Instant::now();
            let Ok(out) = solve_by_oll(c, &Default::default(), &Deadline::NONE, Backend::Cadical) else {
                panic!("infeasible")
            };
            ours_s += t.elapsed().as_secs_f64();
            assert_eq!(out.cost, out.lower_bound, "wall_len {wall_len}: a component not proven");
            ours_total += out.cost;
            let t = std::time::Instant::now();
            match wpm1::optimum_within(&as_wpm1(c), Some(Duration::from_secs(20))) {
                Some(independent) => {
                    assert_eq!(out.cost, independent, "wall_len {wall_len}: component of {} variables", c.vars.len());
                    checked += 1;
                    largest = largest.max(c.vars.len());
                }
                None => unchecked += 1,
            }
            independent_s += t.elapsed().as_secs_f64();
        }
        let options = DeriveOptions { certify: Certify::Formulas, ..DeriveOptions::default() };
        let d = derive(&p, &map, &options).expect("derive");
        assert!(d.optimal);
        assert_eq!(ours_total + cnf.offset, d.falsified_weight, "wall_len {wall_len}: components sum to the optimum");
        eprintln!(
            "1000² wall_len {wall_len}: optimum {}; {} components, {checked} checked by the independent solver \
             (largest {largest} variables), {unchecked} beyond its 20 s; OLL {ours_s:.1} s, independent {independent_s:.1} s",
            d.falsified_weight,
            comps.len()
        );
    }
}
