//! The larger-mass filter: every uncertain cell (Θ or ∅) takes the side, e or o,
//! with more mass; a tie (a vacuous cell, say) leaves it as it is (SEMANTICS §9.3).
//! It is the yardstick of `gridlore bench reveal`: what the evidence alone decides.

use crate::map::{CategoricalMap, Mass, MassMap, State};

/// The side of larger mass, `None` on a tie.
pub fn larger_side(m: &Mass) -> Option<State> {
    let (e, o) = (m.get(State::Empty), m.get(State::Occupied));
    if e > o {
        Some(State::Empty)
    } else if o > e {
        Some(State::Occupied)
    } else {
        None
    }
}

/// The categorized `masses` with every uncertain cell set to its [`larger_side`].
pub fn larger_mass(masses: &MassMap) -> CategoricalMap {
    masses.map(|m| {
        let s = m.categorize();
        if s.is_fixed() {
            s
        } else {
            larger_side(m).unwrap_or(s)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Grid;

    #[test]
    fn uncertain_cells_take_the_larger_side_and_ties_stay() {
        let cells = vec![
            Mass::new(0.0, 0.2, 0.0, 0.8),   // Θ leaning empty
            Mass::new(0.6, 0.1, 0.25, 0.05), // ∅ leaning occupied
            Mass::VACUOUS,                   // a tie stays Θ
            Mass::new(0.0, 0.1, 0.9, 0.0),   // fixed o stays
        ];
        let map = Grid::from_cells(4, 1, cells).expect("shape");
        let out = larger_mass(&map);
        assert_eq!(out.cells(), [State::Empty, State::Occupied, State::Unknown, State::Occupied]);
    }
}
