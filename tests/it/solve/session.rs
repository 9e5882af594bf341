//! Live re-derivation: a `Session` after random sequences of updates equals a
//! from-scratch derivation of the same map, bit for bit (derived map, weights,
//! lower bound, per-rule figures and sizes), for programs with windows, lines,
//! rectangles, offsets, a hard rule, priority levels, revised cells and
//! mass-scaled weights; a failed update leaves the session as it was.

use gridlore::check;
use gridlore::derive::{derive, Derivation};
use gridlore::map::evidence::Evidence;
use gridlore::map::{CategoricalMap, Cell, Grid, Mass, State};
use gridlore::session::{Session, SessionOptions};
use proptest::prelude::*;
use std::sync::Arc;

pub(super) fn program(source: &str) -> gridlore::ir::Program {
    check::load("session.rules", source, &[]).expect("rules").program
}

pub(super) fn office(wall_len: u32) -> gridlore::ir::Program {
    let set = [("wall_len".to_string(), wall_len.to_string())];
    check::analyse(gridlore::OFFICE_RULES, &set).expect("office rules").program
}

pub(super) const LEVELLED: &str = "\
rule default weight 1 { then cell(here) is fused(here) }
rule empty weight 5 @ 2 {
  when count(n in moore(1): fused(n) is empty) >= 37.5%
  then count(n in moore(1): cell(n) is empty) >= 75% and cell(here) is empty
}
rule wall weight 10 @ 1 {
  for some w in lines(3)
  when count(n in w except here: fused(n) is occupied) >= 70%
  then all(n in w: cell(n) is occupied)
}
";

pub(super) const SHAPES: &str = "\
rule keep weight 2 { then cell(here) is fused(here) }
rule block weight 3 {
  for some w in rects(2, 3, rotations)
  when count(n in w: fused(n) is occupied) >= 3
  then all(n in w: cell(n) is occupied)
}
rule shifted weight 4 {
  when fused(here + (2, -1)) is empty
  then cell(here + (1, 0)) is empty or count(n in vonneumann(2) around here + (0, 2): cell(n) is empty) >= 2
}
rule long weight 1 {
  for some w in lines(2..4, horizontal, vertical)
  then count(n in w: cell(n) is occupied) == size(w) - 1
}
";

pub(super) const HARD: &str = "\
rule keep weight 1 { then cell(here) is fused(here) }
rule decided hard {
  when count(n in moore(1): fused(n) is occupied) >= 4
  then cell(here) is occupied or cell(here + (1, 0)) is empty
}
rule wall weight 6 {
  for some w in lines(4)
  when count(n in w except here: fused(n) is occupied) >= 2
  then all(n in w: cell(n) is occupied)
}
";

pub(super) const REVISED: &str = "\
revise occupied weight 3
rule default weight 1 { then cell(here) is fused(here) }
rule lonely weight 2 {
  at occupied
  when count(n in moore(1): fused(n) is occupied) == 0
  then cell(here) is empty
}
rule wall weight 5 {
  for some w in lines(3)
  when count(n in w except here: fused(n) is occupied) >= 1
  then all(n in w: cell(n) is occupied)
}
";

pub(super) const MASSES: &str = "\
rule default weight 2 { then cell(here) is fused(here) }
rule evidence weight 10 * mass(here, occupied) + 5 * belief(here + (1, 0), empty) {
  then cell(here) is occupied
}
rule trusted weight 3 {
  when mass(here, unknown) < 40% and plausibility(here + (0, 1), empty) > mass(here, occupied)
  then count(n in moore(1): cell(n) is empty) >= 50%
}
";

pub(super) const REGIONS: &str = "\
rule default weight 1 { then cell(here) is fused(here) }
rule pocket weight 2 * size(r) {
  for each r in regions(uncertain, vonneumann, max 4)
  then all(n in r: cell(n) is empty)
}
";

pub(super) fn state_of(k: u8) -> State {
    match k % 10 {
        0..=3 => State::Empty,
        4..=6 => State::Occupied,
        7 | 8 => State::Unknown,
        _ => State::Conflict,
    }
}

pub(super) fn mass_of(parts: [u8; 4]) -> Mass {
    let total: f64 = parts.iter().map(|&p| f64::from(p)).sum::<f64>().max(1.0);
    if parts.iter().all(|&p| p == 0) {
        return Mass::VACUOUS;
    }
    let m = parts.map(|p| f64::from(p) / total);
    Mass([m[0], m[1], m[2], 1.0 - m[0] - m[1] - m[2]])
}

/// One update: a rectangle of new states, or a few scattered cells.
#[derive(Clone, Debug)]
enum Change {
    Rect { x: u32, y: u32, w: u32, h: u32, states: Vec<u8> },
    Cells(Vec<(u32, u32, u8, [u8; 4])>),
}

fn change() -> impl Strategy<Value = Change> {
    prop_oneof![
        (0u32..20, 0u32..20, 1u32..7, 1u32..7, prop::collection::vec(any::<u8>(), 49))
            .prop_map(|(x, y, w, h, states)| Change::Rect { x, y, w, h, states }),
        prop::collection::vec((0u32..20, 0u32..20, any::<u8>(), any::<[u8; 4]>()), 1..6).prop_map(Change::Cells),
    ]
}

fn map_strategy() -> impl Strategy<Value = CategoricalMap> {
    (3u32..16, 3u32..14).prop_flat_map(|(w, h)| {
        prop::collection::vec(any::<u8>(), (w * h) as usize)
            .prop_map(move |ks| Grid::from_cells(w, h, ks.into_iter().map(state_of).collect()).expect("shape"))
    })
}

/// The cells and new values of a change on a map of this size (clipped to it).
fn cells_of(change: &Change, map: &CategoricalMap) -> Vec<(Cell, State, Mass)> {
    let (w, h) = (map.width(), map.height());
    match change {
        Change::Rect { x, y, w: rw, h: rh, states } => {
            let (x0, y0) = (x % w, y % h);
            let mut out = Vec::new();
            for dy in 0..*rh {
                for dx in 0..*rw {
                    let (cx, cy) = (x0 + dx, y0 + dy);
                    if cx < w && cy < h {
                        let s = state_of(states[(dy * 7 + dx) as usize]);
                        out.push((Cell::new(cx, cy), s, Mass::categorical(s)));
                    }
                }
            }
            out
        }
        Change::Cells(cells) => cells
            .iter()
            .map(|&(x, y, _, parts)| {
                let m = mass_of(parts);
                (Cell::new(x % w, y % h), m.categorize(), m)
            })
            .collect(),
    }
}

pub(super) fn figures(d: &Derivation) -> serde_json::Value {
    serde_json::json!({
        "optimal": d.optimal,
        "satisfied": d.satisfied_weight,
        "falsified": d.falsified_weight,
        "lower_bound": d.lower_bound,
        "levels": d.levels,
        "per_rule": d.per_rule,
        "instances": d.stats.instances,
        "variables": d.stats.variables,
        "hard_clauses": d.stats.hard_clauses,
        "soft_literals": d.stats.soft_literals,
        "components": d.stats.components,
    })
}

/// The session's derivation against a from-scratch one of its map.
fn check_equal(session: &Session, options: &SessionOptions, step: usize) -> Result<(), TestCaseError> {
    let evidence = session.evidence().cloned().map(Arc::new);
    let scratch = derive(session.program(), session.map(), &options.derive_options(evidence));
    let scratch = match scratch {
        Ok(d) => d,
        Err(e) => return Err(TestCaseError::fail(format!("step {step}: the session's map does not derive: {e}"))),
    };
    let live = session.derivation();
    let differ: Vec<Cell> = (0..live.derived.len())
        .map(|i| live.derived.cell_at(i))
        .filter(|c| live.derived.get(*c) != scratch.derived.get(*c))
        .collect();
    prop_assert!(differ.is_empty(), "step {}: the derived maps differ at {:?}", step, differ);
    prop_assert_eq!(figures(&live), figures(&scratch), "step {}", step);
    Ok(())
}

/// Runs the updates; each either succeeds (and the session equals a derivation
/// of the new map) or fails like a derivation of the new map and leaves the session as it was.
fn run(
    program: gridlore::ir::Program,
    map: CategoricalMap,
    changes: &[Change],
    masses: bool,
    options: SessionOptions,
) -> Result<(), TestCaseError> {
    let evidence = masses.then(|| Evidence::of_states(&map));
    let mut session = match Session::new(program.clone(), map.clone(), evidence.clone(), options.clone()) {
        Ok(s) => s,
        Err(_) => {
            let e = evidence.map(Arc::new);
            prop_assert!(derive(&program, &map, &options.derive_options(e)).is_err(), "only the session fails");
            return Ok(());
        }
    };
    check_equal(&session, &options, 0)?;
    for (step, change) in changes.iter().enumerate() {
        let before = (session.map().clone(), session.derived().clone(), figures(&session.derivation()));
        let cells = cells_of(change, session.map());
        let result = if masses {
            session.set_masses(&cells.iter().map(|(c, _, m)| (*c, *m)).collect::<Vec<_>>())
        } else {
            session.set_states(&cells.iter().map(|(c, s, _)| (*c, *s)).collect::<Vec<_>>())
        };
        match result {
            Ok(update) => {
                // The cells reported changed are exactly those whose derived state moved.
                let moved: Vec<Cell> = (0..before.1.len())
                    .map(|i| before.1.cell_at(i))
                    .filter(|c| before.1.get(*c) != session.derived().get(*c))
                    .collect();
                prop_assert_eq!(&update.changed, &moved, "step {}", step + 1);
                check_equal(&session, &options, step + 1)?;
            }
            Err(_) => {
                let mut new_map = session.map().clone();
                for (c, s, _) in &cells {
                    *new_map.get_mut(*c) = *s;
                }
                let e = session.evidence().cloned().map(Arc::new);
                prop_assert!(
                    derive(session.program(), &new_map, &options.derive_options(e)).is_err() || masses,
                    "step {}: the session failed where a derivation succeeds",
                    step + 1
                );
                prop_assert_eq!(session.map(), &before.0, "step {}: the map was not restored", step + 1);
                prop_assert_eq!(session.derived(), &before.1);
                prop_assert_eq!(figures(&session.derivation()), before.2.clone());
            }
        }
    }
    Ok(())
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn session_office_short_walls(map in map_strategy(), changes in prop::collection::vec(change(), 1..6)) {
        run(office(3), map, &changes, false, SessionOptions::default())?;
    }

    #[test]
    fn session_office_default(map in map_strategy(), changes in prop::collection::vec(change(), 1..6)) {
        run(office(5), map, &changes, false, SessionOptions::default())?;
    }

    #[test]
    fn session_office_totalizer_one_thread(map in map_strategy(), changes in prop::collection::vec(change(), 1..5)) {
        let options = SessionOptions {
            encoding: gridlore::lower::encode::card::CardEncoding::Totalizer,
            threads: 1,
            ..SessionOptions::default()
        };
        run(office(4), map, &changes, false, options)?;
    }

    #[test]
    fn session_priorities(map in map_strategy(), changes in prop::collection::vec(change(), 1..6)) {
        run(program(LEVELLED), map, &changes, false, SessionOptions::default())?;
    }

    #[test]
    fn session_shapes_and_offsets(map in map_strategy(), changes in prop::collection::vec(change(), 1..6)) {
        run(program(SHAPES), map, &changes, false, SessionOptions::default())?;
    }

    #[test]
    fn session_hard_rule(map in map_strategy(), changes in prop::collection::vec(change(), 1..6)) {
        run(program(HARD), map, &changes, false, SessionOptions::default())?;
    }

    #[test]
    fn session_revised_cells(map in map_strategy(), changes in prop::collection::vec(change(), 1..6)) {
        run(program(REVISED), map, &changes, false, SessionOptions::default())?;
    }

    #[test]
    fn session_mass_scaled_weights(map in map_strategy(), changes in prop::collection::vec(change(), 1..6)) {
        run(program(MASSES), map, &changes, true, SessionOptions::default())?;
    }

    #[test]
    fn session_regions_derive_whole(map in map_strategy(), changes in prop::collection::vec(change(), 1..4)) {
        run(program(REGIONS), map, &changes, false, SessionOptions::default())?;
    }
}

#[cfg(feature = "batsat")]
proptest! {
    #![proptest_config(config(24))]

    #[test]
    fn session_batsat(map in map_strategy(), changes in prop::collection::vec(change(), 1..5)) {
        let options = SessionOptions { backend: gridlore::solve::sat::Backend::Batsat, ..SessionOptions::default() };
        run(office(3), map, &changes, false, options)?;
    }
}

/// A long wall: one component of many variables, solved by OLL, split and
/// merged by updates far from most of its cells.
#[test]
fn session_long_wall_split_and_merged() {
    let mut rows = vec![".".repeat(40); 9];
    rows[4] = "#".repeat(40);
    let mut map = crate::support::map_from_rows(&rows.iter().map(String::as_str).collect::<Vec<_>>());
    for x in (3..40).step_by(3) {
        *map.get_mut(Cell::new(x, 4)) = State::Unknown;
        *map.get_mut(Cell::new(x, 5)) = State::Conflict;
    }
    let options = SessionOptions::default();
    let mut session = Session::new(office(5), map, None, options.clone()).expect("session");
    check_equal(&session, &options, 0).expect("equal");
    let steps: [&[(Cell, State)]; 4] = [
        &[(Cell::new(20, 4), State::Empty)],
        &[(Cell::new(20, 4), State::Occupied), (Cell::new(21, 4), State::Unknown)],
        &[(Cell::new(0, 0), State::Unknown), (Cell::new(39, 8), State::Conflict)],
        &[(Cell::new(21, 4), State::Occupied)],
    ];
    for (i, cells) in steps.iter().enumerate() {
        let update = session.set_states(cells).expect("update");
        assert!(!update.whole, "no level changed");
        check_equal(&session, &options, i + 1).expect("equal");
    }
    // Setting a cell to its own state changes nothing and grounds nothing.
    let same = session.set_states(&[(Cell::new(21, 4), State::Occupied)]).expect("update");
    assert_eq!((same.fused_changed, same.reground, same.changed.len()), (0, 0, 0));
    // Outside the map: an error, nothing changed.
    assert!(session.set_states(&[(Cell::new(40, 0), State::Empty)]).is_err());
    check_equal(&session, &options, 9).expect("equal");
}
