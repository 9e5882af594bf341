//! The paper's baseline filter (Section 6.1, SEMANTICS §6).

use crate::map::{CategoricalMap, State};

/// Tie order of the baseline, first wins (SEMANTICS §6 **Decision**).
pub const TIE_ORDER: [State; 4] = [State::Occupied, State::Empty, State::Unknown, State::Conflict];

/// Replaces every uncertain cell (Θ or ∅) of `input` with the most frequent
/// categorical state among its N8 neighbours *in the input*; ties are broken
/// in [`TIE_ORDER`]. All four states count. One pass, no propagation: a
/// decision never influences another cell's decision.
///
/// A cell without neighbours (a 1 × 1 map) has no evidence and keeps its state.
pub fn baseline(input: &CategoricalMap) -> CategoricalMap {
    let mut out = input.clone();
    for c in input.positions() {
        if input.get(c).is_fixed() {
            continue;
        }
        if let Some(s) = most_frequent_neighbour(input, c.x as i64, c.y as i64) {
            *out.get_mut(c) = s;
        }
    }
    out
}

/// The most frequent state among the N8 neighbours of (x, y), or `None`
/// when the cell has none.
fn most_frequent_neighbour(map: &CategoricalMap, x: i64, y: i64) -> Option<State> {
    let mut counts = [0usize; 4];
    let mut any = false;
    for dy in -1..=1 {
        for dx in -1..=1 {
            if (dx, dy) == (0, 0) {
                continue;
            }
            if let Some(s) = map.at(x + dx, y + dy) {
                counts[s.mask() as usize] += 1;
                any = true;
            }
        }
    }
    // `max_by_key` keeps the last maximum; scanning the tie order reversed
    // makes the first state of the order win.
    any.then(|| TIE_ORDER.into_iter().rev().max_by_key(|s| counts[s.mask() as usize])).flatten()
}
