//! The reveal metrics on hand-made maps, against numbers worked out by hand.

use gridlore::eval::larger_mass::larger_mass;
use gridlore::eval::reveal::{score, CellClass};
use gridlore::map::{Grid, Mass, State};

const E: State = State::Empty;
const O: State = State::Occupied;
const U: State = State::Unknown;

#[test]
fn classes_counts_and_ratios_follow_the_definitions() {
    let lean_e = Mass::new(0.0, 0.27, 0.0, 0.73);
    let lean_o = Mass::new(0.0, 0.0, 0.3, 0.7);
    let conflict = Mass::new(0.5, 0.2, 0.1, 0.2);
    let seen_e = Mass::categorical(E);
    let seen_o = Mass::categorical(O);
    let v = Mass::VACUOUS;
    // Ten cells in a row.
    let thinned = Grid::from_cells(10, 1, vec![lean_e, lean_e, lean_o, v, v, v, conflict, seen_e, seen_o, v]).unwrap();
    let derived = Grid::from_cells(10, 1, vec![E, O, O, E, U, O, E, E, E, E]).unwrap();
    let full = Grid::from_cells(10, 1, vec![E, E, E, E, E, O, O, E, E, U]).unwrap();
    let s = score(&thinned, &derived, &full).unwrap();
    // Lean: cells 0 (right), 1 (wrong), 2 (wrong): 3 revealed, 3 decided, 1 right.
    assert_eq!((s.lean.revealed, s.lean.decided, s.lean.right), (3, 3, 1));
    // Vacuous: cells 3 (right), 4 (undecided), 5 (right); cell 9 is uncertain in the full map too.
    assert_eq!((s.vacuous.revealed, s.vacuous.decided, s.vacuous.right), (3, 2, 2));
    // Conflict: cell 6, decided e where the full map has o.
    assert_eq!((s.conflict.revealed, s.conflict.decided, s.conflict.right), (1, 1, 0));
    // Seen: cell 8 was o and became e, which the full map confirms; cell 7 kept its state.
    assert_eq!((s.seen_changed, s.seen_confirmed), (1, 1));
    assert_eq!((s.unrevealed, s.unrevealed_decided), (1, 1));
    let all = s.all();
    assert_eq!((all.revealed, all.decided, all.right), (7, 6, 3));
    assert_eq!(all.precision(), Some(0.5));
    assert_eq!(all.recall(), Some(3.0 / 7.0));
    assert_eq!(s.vacuous.decided_share(), Some(2.0 / 3.0));
    assert_eq!(CellClass::of(&v), Some(CellClass::Vacuous));
    assert_eq!(CellClass::of(&seen_o), None);

    // The larger-mass filter decides the lean cells and the conflict by their masses, never a vacuous one.
    let lm = score(&thinned, &larger_mass(&thinned), &full).unwrap();
    assert_eq!((lm.lean.decided, lm.lean.right), (3, 2));
    assert_eq!((lm.vacuous.decided, lm.conflict.decided, lm.conflict.right), (0, 1, 0));
}

#[test]
fn maps_of_different_sizes_are_refused() {
    let thinned = Grid::filled(3, 2, Mass::VACUOUS);
    let derived = Grid::filled(3, 2, U);
    let full = Grid::filled(2, 3, E);
    let err = score(&thinned, &derived, &full).unwrap_err();
    assert!(err.to_string().contains("same grid"), "{err}");
}
