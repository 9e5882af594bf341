//! Counting fused states along line windows in constant time.
//!
//! Wall-like rules count, for every cell and each of its 4·L windows, how many
//! cells of the window were seen in some state: with 23-cell windows that is
//! about 2,000 cell tests per cell. Cumulative counts along each direction
//! turn every window count into one subtraction. They are built lazily, once
//! per (direction, state set) a program uses.

use crate::ir::Direction;
use crate::map::{CategoricalMap, Cell, StateSet};
use std::sync::OnceLock;

/// Per (direction, state set), cumulative counts of fused states along every line of the map, built on first use.
pub struct LineCounts<'a> {
    map: &'a CategoricalMap,
    /// Indexed by direction (in `Direction::ALL` order) × 16 + state-set bits.
    tables: Vec<OnceLock<Vec<u32>>>,
}

impl<'a> LineCounts<'a> {
    /// Counts over `map`, with no table built yet (64 slots: 4 directions × 16 state sets).
    pub fn new(map: &'a CategoricalMap) -> LineCounts<'a> {
        LineCounts { map, tables: (0..64).map(|_| OnceLock::new()).collect() }
    }

    /// Bytes of the tables built so far: one `u32` per cell each.
    pub fn bytes(&self) -> u64 {
        let built = self.tables.iter().filter(|t| t.get().is_some()).count() as u64;
        built * table_bytes(self.map)
    }

    /// Cells of `states` among the `len` cells from (x, y) in steps of (sx, sy); the window lies inside the map.
    pub fn count(&self, x: i64, y: i64, sx: i64, sy: i64, len: u32, states: StateSet) -> u32 {
        let dir = match (sx, sy) {
            (1, 0) => 0,
            (0, 1) => 1,
            (1, 1) => 2,
            _ => 3,
        };
        let table =
            self.tables[dir * 16 + states.bits() as usize].get_or_init(|| self.build(Direction::ALL[dir], states));
        let w = self.map.width() as i64;
        let last = (y + (len as i64 - 1) * sy) * w + x + (len as i64 - 1) * sx;
        let before = (x - sx, y - sy);
        let prior = if self.map.contains(before.0, before.1) { table[(before.1 * w + before.0) as usize] } else { 0 };
        table[last as usize] - prior
    }

    /// t[c] = cells of `states` on the ray through c, from where it enters the map up to c.
    fn build(&self, d: Direction, states: StateSet) -> Vec<u32> {
        let (w, h) = (self.map.width() as i64, self.map.height() as i64);
        let (sx, sy) = d.step();
        let (sx, sy) = (sx as i64, sy as i64);
        let mut t = vec![0u32; self.map.len()];
        let visit = |x: i64, y: i64, t: &mut Vec<u32>| {
            let here = states.contains(*self.map.get(Cell::new(x as u32, y as u32))) as u32;
            let (px, py) = (x - sx, y - sy);
            let prior = if self.map.contains(px, py) { t[(py * w + px) as usize] } else { 0 };
            t[(y * w + x) as usize] = prior + here;
        };
        // Visit every cell after its predecessor along the direction: column by
        // column when the step moves in x, row by row otherwise.
        if sx != 0 {
            for x in 0..w {
                for y in 0..h {
                    visit(x, y, &mut t);
                }
            }
        } else {
            for y in 0..h {
                for x in 0..w {
                    visit(x, y, &mut t);
                }
            }
        }
        t
    }
}

/// Bytes of one line-count table over `map`.
pub fn table_bytes(map: &CategoricalMap) -> u64 {
    map.len() as u64 * std::mem::size_of::<u32>() as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Grid, State};

    #[test]
    fn window_counts_match_direct_counts() {
        let states = [State::Empty, State::Occupied, State::Unknown, State::Conflict];
        let cells: Vec<State> = (0..7 * 5).map(|i| states[(i * 7 + i / 3) % 4]).collect();
        let map = Grid::from_cells(7, 5, cells).expect("shape");
        let lc = LineCounts::new(&map);
        for set in 0..16u8 {
            let set = StateSet::from_bits(set);
            for (sx, sy) in [(1i64, 0i64), (0, 1), (1, 1), (1, -1)] {
                for len in 1..=5u32 {
                    for y in 0..5i64 {
                        for x in 0..7i64 {
                            let (ex, ey) = (x + (len as i64 - 1) * sx, y + (len as i64 - 1) * sy);
                            if !map.contains(ex, ey) {
                                continue;
                            }
                            let direct = (0..len as i64)
                                .filter(|i| set.contains(*map.at(x + i * sx, y + i * sy).expect("inside")))
                                .count() as u32;
                            assert_eq!(lc.count(x, y, sx, sy, len, set), direct);
                        }
                    }
                }
            }
        }
    }
}
