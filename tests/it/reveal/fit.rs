//! `fit --reveal` learns from a log's own later scans: on a tiny synthetic log whose full map
//! shows the short gaps of a wall to be open, the fit puts the free-line rule above the wall rule.

use gridlore::bench::reveal::LogCase;
use gridlore::check::Root;
use gridlore::fit::{fit, FitOptions, Objective};
use gridlore::ir::Value;
use gridlore::map::{Grid, Mass, State};
use gridlore::mapping::GridFrame;

/// Blocks of a floor row, a wall with a two-cell gap no kept scan reached, a floor row; the
/// full log saw through every gap.
fn gaps_log() -> LogCase {
    let rows = ["........", "###??###", "........"];
    let (w, h) = (8, 3 * 4);
    let mut thinned = Grid::filled(w, h, Mass::VACUOUS);
    let mut full = Grid::filled(w, h, State::Unknown);
    for block in 0..4 {
        for (i, row) in rows.iter().enumerate() {
            let y = block * 3 + (2 - i as u32);
            for (x, ch) in row.chars().enumerate() {
                let c = gridlore::map::Cell::new(x as u32, y);
                let (m, f) = match ch {
                    '.' => (Mass::categorical(State::Empty), State::Empty),
                    '#' => (Mass::categorical(State::Occupied), State::Occupied),
                    _ => (Mass::VACUOUS, State::Empty),
                };
                *thinned.get_mut(c) = m;
                *full.get_mut(c) = f;
            }
        }
    }
    LogCase {
        name: "gaps".into(),
        frame: GridFrame { origin: [0.0, 0.0], resolution: 0.05, width: w, height: h },
        scans: 8,
        kept: 2,
        full_masses: full.map(|s| Mass::categorical(*s)),
        thinned,
        full,
    }
}

#[test]
fn a_fit_on_a_synthetic_log_puts_the_rule_the_later_scans_confirm_first() {
    let root = Root::text(
        "scans.rules",
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/rules/scans.rules")).unwrap(),
    );
    let example = gaps_log().example();
    let options = FitOptions {
        objective: Objective::Precise,
        precision_floor: 0.9,
        only: vec!["w_between".into(), "w_wall".into()],
        ..FitOptions::default()
    };
    // w_between 16 against w_wall 30: a doubling of either step passes the other, never ties it.
    let start = [("w_between".to_owned(), "16".to_owned())];
    let result = fit(&[root], &start, &[example], &[], &options, &|_| {}).unwrap();
    let value = |name: &str| result.knobs.iter().find(|k| k.name == name).map(|k| k.fitted).unwrap();
    let (Value::Weight(between), Value::Weight(wall)) = (value("w_between"), value("w_wall")) else {
        panic!("weights are integers")
    };
    // The shipped order (wall above free line) closes every gap: 8 revealed cells, all wrong.
    let (before, after) = result.train_pooled();
    assert_eq!((before.uncertain, before.correct, before.wrong), (8, 0, 8));
    assert!(between > wall, "fitted w_between {between}, w_wall {wall}");
    assert_eq!((after.correct, after.wrong), (8, 0));
}
