//! Fusion laws of the conjunctive rule, the paper's Figure 1, categorical ties.

use gridlore::format::{read_categorical, read_mass};
use gridlore::map::{categorize, fuse, Cell, Fusion, Grid, Mass, MassMap, State};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/fig1").join(name)
}

fn arb_mass() -> impl Strategy<Value = Mass> {
    proptest::array::uniform4(0.0f64..1.0).prop_map(|v| {
        let s: f64 = v.iter().sum::<f64>() + 1e-9;
        let mut m = v.map(|x| x / s);
        m[3] = 1.0 - m[0] - m[1] - m[2];
        Mass(m)
    })
}

fn arb_map(w: u32, h: u32) -> impl Strategy<Value = MassMap> {
    proptest::collection::vec(arb_mass(), (w * h) as usize).prop_map(move |c| Grid::from_cells(w, h, c).expect("shape"))
}

fn close(a: &MassMap, b: &MassMap) -> bool {
    a.cells().iter().zip(b.cells()).all(|(x, y)| x.0.iter().zip(y.0).all(|(p, q)| (p - q).abs() < 1e-12))
}

fn fused(maps: &[&MassMap]) -> MassMap {
    fuse(maps.iter().map(|m| ("m", (*m).clone()))).expect("same shapes").expect("some maps")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn conjunctive_fusion_laws(a in arb_map(4, 3), b in arb_map(4, 3), c in arb_map(4, 3)) {
        prop_assert!(close(&fused(&[&a, &b]), &fused(&[&b, &a])), "commutative");
        let ab_c = fused(&[&fused(&[&a, &b]), &c]);
        let a_bc = fused(&[&a, &fused(&[&b, &c])]);
        prop_assert!(close(&ab_c, &a_bc), "associative");
        let vacuous = Grid::filled(4, 3, Mass::VACUOUS);
        prop_assert!(close(&fused(&[&a, &vacuous]), &a), "vacuous is neutral");
        // The result is again a mass function: no negative mass, sum 1.
        for m in fused(&[&a, &b, &c]).cells() {
            prop_assert!(m.validate().is_ok(), "{m:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    #[test]
    fn parallel_fusion_equals_cell_by_cell(a in arb_map(300, 250), b in arb_map(300, 250)) {
        // 75,000 cells: above the threshold where fusion runs on several threads.
        let f = fused(&[&a, &b]);
        for i in 0..f.len() {
            prop_assert_eq!(f.cells()[i], a.cells()[i].combine(&b.cells()[i]));
        }
        let cat = categorize(&f);
        for i in 0..f.len() {
            prop_assert_eq!(cat.cells()[i], f.cells()[i].categorize());
        }
    }
}

#[test]
fn conflict_of_one_cell_by_hand() {
    // m1 = (∅ .1, e .5, o .2, Θ .2), m2 = (∅ 0, e .3, o .3, Θ .4):
    // e = .15 + .20 + .06 = .41; o = .06 + .08 + .06 = .20; Θ = .08; ∅ = .31.
    let m = Mass::new(0.1, 0.5, 0.2, 0.2).combine(&Mass::new(0.0, 0.3, 0.3, 0.4));
    let want = [0.31, 0.41, 0.20, 0.08];
    for (got, want) in m.0.iter().zip(want) {
        assert!((got - want).abs() < 1e-12, "{m:?}");
    }
}

#[test]
fn shape_mismatch_names_both_files() {
    let mut f = Fusion::new();
    f.add("a.npy", Grid::filled(3, 2, Mass::VACUOUS)).expect("first");
    let err = f.add("b.npy", Grid::filled(2, 3, Mass::VACUOUS)).expect_err("shapes differ");
    let text = err.to_string();
    assert!(text.contains("`a.npy` (3×2 cells)") && text.contains("`b.npy` (2×3 cells)"), "{text}");
}

#[test]
fn figure_one_numbers() {
    let m1 = read_mass(&example("m1.npy")).expect("m1");
    let m2 = read_mass(&example("m2.npy")).expect("m2");
    let f = fused(&[&m1, &m2]);
    let at = |x, y, s| f.get(Cell::new(x, y)).get(s);
    // The paper's text (Examples 2 and 3): (4,0) fuses m1(e) = 0.9 and m2(o) = 0.9
    // to m(∅) = 0.9·0.9 = 0.81; (0,4) m(e) = 0.9; (3,1) m(o) = 0.9.
    assert_eq!(m1.get(Cell::new(4, 0)).get(State::Empty), 0.9);
    assert_eq!(m2.get(Cell::new(4, 0)).get(State::Occupied), 0.9);
    assert!((at(4, 0, State::Conflict) - 0.81).abs() < 1e-12);
    assert!((at(0, 4, State::Empty) - 0.9).abs() < 1e-12);
    assert!((at(3, 1, State::Occupied) - 0.9).abs() < 1e-12);
    // (0,2) and (4,3): high Θ in one input only, reduced by the fusion.
    assert_eq!(m1.get(Cell::new(0, 2)).get(State::Unknown), 0.8);
    assert_eq!(m2.get(Cell::new(4, 3)).get(State::Unknown), 0.7);
    assert!(at(0, 2, State::Unknown) < 0.1 && at(4, 3, State::Unknown) < 0.1);
    // Fig. 1d's unknown cells keep m(Θ) = 0.8 and 0.7.
    assert!((at(1, 3, State::Unknown) - 0.8).abs() < 1e-12);
    assert!((at(2, 1, State::Unknown) - 0.7).abs() < 1e-12);
    // The committed fused map is this fusion, and it categorizes to the committed Fig. 1d.
    assert!(close(&read_mass(&example("fused.npy")).expect("fused"), &f));
    let fig1d = read_categorical(&example("fig1d.map")).expect("fig1d");
    assert_eq!(categorize(&f), fig1d);
}

#[test]
fn figure_one_d_is_the_papers() {
    // Fig. 1d of the paper, rows top-down (y = 4 first).
    let paper = "....#\n.?..#\n....#\n##?##\n....!\n";
    let file = std::fs::read_to_string(example("fig1d.map")).expect("fig1d.map");
    assert_eq!(file, paper);
}

#[test]
fn categorical_ties_never_hide_conflicts_or_obstacles() {
    let cases = [
        (Mass::new(0.4, 0.4, 0.1, 0.1), State::Conflict),
        (Mass::new(0.1, 0.0, 0.45, 0.45), State::Occupied),
        (Mass::new(0.0, 0.4, 0.4, 0.2), State::Occupied),
        (Mass::new(0.1, 0.45, 0.0, 0.45), State::Empty),
        (Mass::new(0.3, 0.3, 0.3, 0.1), State::Conflict),
        (Mass::VACUOUS, State::Unknown),
    ];
    for (m, want) in cases {
        assert_eq!(m.categorize(), want, "{m:?}");
    }
}
