//! rules/scans.rules on a mass map: the evidence decides lean cells as the larger-mass filter does,
//! the neighbours a conflict.

use gridlore::check::{load_roots, Root};
use gridlore::derive::{derive, DeriveOptions};
use gridlore::eval::larger_mass::larger_mass;
use gridlore::map::evidence::Evidence;
use gridlore::map::{Cell, Grid, Mass, State};
use std::sync::Arc;

#[test]
fn scans_rules_follow_the_evidence_where_it_leans() {
    let root = Root::text(
        "scans.rules",
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/rules/scans.rules")).unwrap(),
    );
    let program = load_roots(&[root], &[]).unwrap().program;
    // Free floor, with lean cells of every kind in it, and a lean wall cell in a wall.
    let mut masses = Grid::filled(7, 5, Mass::categorical(State::Empty));
    for x in 0..7 {
        *masses.get_mut(Cell::new(x, 4)) = Mass::categorical(State::Occupied);
    }
    let lean = [
        (Cell::new(3, 4), Mass::new(0.0, 0.0, 0.3, 0.7)), // a wall cell hit once, weakly
        (Cell::new(1, 1), Mass::new(0.0, 0.27, 0.0, 0.73)), // one pass
        (Cell::new(3, 2), Mass::new(0.0, 0.1, 0.35, 0.55)), // amid floor, but leaning occupied
    ];
    let conflict = Cell::new(5, 1); // leaning occupied, amid floor
    *masses.get_mut(conflict) = Mass::new(0.6, 0.1, 0.2, 0.1);
    for (c, m) in lean {
        *masses.get_mut(c) = m;
    }
    let input = masses.map(|m| m.categorize());
    let options = DeriveOptions { evidence: Some(Arc::new(Evidence::of_masses(&masses))), ..DeriveOptions::default() };
    let derived = derive(&program, &input, &options).unwrap().derived;
    let filter = larger_mass(&masses);
    for (c, _) in lean {
        assert_eq!(derived.get(c), filter.get(c), "at {c}");
    }
    assert_eq!(*derived.get(Cell::new(3, 2)), State::Occupied, "the evidence outweighs the floor around it");
    assert_eq!(*filter.get(conflict), State::Occupied);
    assert_eq!(*derived.get(conflict), State::Empty, "a conflict takes the side of its neighbours");
}
