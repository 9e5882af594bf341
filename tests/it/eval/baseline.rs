//! The baseline filter of SEMANTICS §6: N8 majority over Y, ties o, e, Θ, ∅.

use gridlore::eval::baseline::{baseline, TIE_ORDER};
use gridlore::format::{parse_text_map as parse, to_text_map as to_text};
use gridlore::map::{Cell, State};

fn run(text: &str) -> String {
    to_text(&baseline(&parse(text).expect("test map")))
}

/// A 3 × 3 map whose centre (∅) has four neighbours in state `a` and four in `b`.
fn tie(a: State, b: State) -> String {
    let (a, b) = (a.to_char(), b.to_char());
    format!("{a}{b}{a}\n{b}!{b}\n{a}{b}{a}\n")
}

#[test]
fn every_pairwise_tie_goes_to_the_earlier_state() {
    for (i, &a) in TIE_ORDER.iter().enumerate() {
        for &b in &TIE_ORDER[i + 1..] {
            for (first, second) in [(a, b), (b, a)] {
                let out = baseline(&parse(&tie(first, second)).expect("map"));
                assert_eq!(*out.get(Cell::new(1, 1)), a, "tie between {first} and {second} must go to {a}");
            }
        }
    }
    assert_eq!(TIE_ORDER, [State::Occupied, State::Empty, State::Unknown, State::Conflict]);
}

#[test]
fn four_way_tie_goes_to_occupied() {
    // Neighbours: two of each state around an unknown centre.
    let out = baseline(&parse("#.?\n!?!\n?.#\n").expect("map"));
    assert_eq!(*out.get(Cell::new(1, 1)), State::Occupied);
}

#[test]
fn majority_beats_tie_order_and_all_states_count() {
    // Five ∅ neighbours against three o: the centre stays a conflict.
    let out = baseline(&parse("!!!\n#?!\n##!\n").expect("map"));
    assert_eq!(*out.get(Cell::new(1, 1)), State::Conflict);
}

#[test]
fn fixed_cells_are_never_changed() {
    // The empty centre is surrounded by walls but is fixed.
    assert_eq!(run("###\n#.#\n###\n"), "###\n#.#\n###\n");
}

/// Decisions read Y only. Left to right in place, cell 2 would see the
/// already-filled o of cell 1 and also become o, and so on down the row.
#[test]
fn no_propagation_of_own_output() {
    // Cell 1: {o, Θ} → o.  Cell 2: {Θ, Θ} → Θ.  Cell 3: {Θ, e} → e.
    assert_eq!(run("#???.\n"), "##?..\n");
}

#[test]
fn border_cells_count_only_inside_neighbours() {
    // Corner (0,0) (∅) has neighbours (1,0) Θ, (0,1) o, (1,1) o → o.
    // Cell (1,0) (Θ) has (0,0) ∅, (2,0) e, (0,1) o, (1,1) o, (2,1) e → tie o/e → o.
    let out = run("##.\n!?.\n");
    assert_eq!(out, "##.\n##.\n");
}

#[test]
fn a_lone_cell_keeps_its_state() {
    assert_eq!(run("?\n"), "?\n");
}
