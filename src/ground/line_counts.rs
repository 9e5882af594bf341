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
    /// The box of cells the tables cover (the whole map unless [`LineCounts::within`]).
    area: Area,
    /// Indexed by direction (in `Direction::ALL` order) × 16 + state-set bits.
    tables: Vec<OnceLock<Vec<u32>>>,
}

/// A box of cells: columns `x0..x0 + w`, rows `y0..y0 + h`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Area {
    /// First column.
    pub x0: i64,
    /// First row.
    pub y0: i64,
    /// Columns.
    pub w: i64,
    /// Rows.
    pub h: i64,
}

impl Area {
    fn contains(&self, x: i64, y: i64) -> bool {
        x >= self.x0 && y >= self.y0 && x < self.x0 + self.w && y < self.y0 + self.h
    }

    fn index(&self, x: i64, y: i64) -> usize {
        ((y - self.y0) * self.w + (x - self.x0)) as usize
    }
}

impl<'a> LineCounts<'a> {
    /// Counts over `map`, with no table built yet (64 slots: 4 directions × 16 state sets).
    pub fn new(map: &'a CategoricalMap) -> LineCounts<'a> {
        let area = Area { x0: 0, y0: 0, w: map.width() as i64, h: map.height() as i64 };
        LineCounts::within(map, area)
    }

    /// Counts over the cells of `area` only (inside `map`): every window counted must lie
    /// in it. Live re-derivation grounds a part of a large map so, without tables over all of it.
    pub fn within(map: &'a CategoricalMap, area: Area) -> LineCounts<'a> {
        LineCounts { map, area, tables: (0..64).map(|_| OnceLock::new()).collect() }
    }

    /// Bytes of the tables built so far: one `u32` per cell each.
    pub fn bytes(&self) -> u64 {
        let built = self.tables.iter().filter(|t| t.get().is_some()).count() as u64;
        built * (self.area.w * self.area.h) as u64 * std::mem::size_of::<u32>() as u64
    }

    /// Cells of `states` among the `len` cells from (x, y) in steps of (sx, sy); the window lies inside the
    /// map (and inside the area of [`LineCounts::within`]).
    pub fn count(&self, x: i64, y: i64, sx: i64, sy: i64, len: u32, states: StateSet) -> u32 {
        let dir = match (sx, sy) {
            (1, 0) => 0,
            (0, 1) => 1,
            (1, 1) => 2,
            _ => 3,
        };
        let table =
            self.tables[dir * 16 + states.bits() as usize].get_or_init(|| self.build(Direction::ALL[dir], states));
        let a = &self.area;
        let last = a.index(x + (len as i64 - 1) * sx, y + (len as i64 - 1) * sy);
        let before = (x - sx, y - sy);
        let prior = if a.contains(before.0, before.1) { table[a.index(before.0, before.1)] } else { 0 };
        table[last] - prior
    }

    /// t[c] = cells of `states` on the ray through c, from where it enters the area up to c.
    fn build(&self, d: Direction, states: StateSet) -> Vec<u32> {
        let a = self.area;
        let (sx, sy) = d.step();
        let (sx, sy) = (sx as i64, sy as i64);
        let mut t = vec![0u32; (a.w * a.h) as usize];
        let visit = |x: i64, y: i64, t: &mut Vec<u32>| {
            let here = states.contains(*self.map.get(Cell::new(x as u32, y as u32))) as u32;
            let (px, py) = (x - sx, y - sy);
            let prior = if a.contains(px, py) { t[a.index(px, py)] } else { 0 };
            t[a.index(x, y)] = prior + here;
        };
        // Visit every cell after its predecessor along the direction: column by
        // column when the step moves in x, row by row otherwise.
        let (xs, ys) = (a.x0..a.x0 + a.w, a.y0..a.y0 + a.h);
        if sx != 0 {
            for x in xs {
                for y in ys.clone() {
                    visit(x, y, &mut t);
                }
            }
        } else {
            for y in ys {
                for x in xs.clone() {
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
                            // Over a box holding the window, the same.
                            let (bx, by) = (x.min(ex) - (x % 2), y.min(ey).saturating_sub(1).max(0));
                            let area = Area { x0: bx.max(0), y0: by, w: 7 - bx.max(0), h: 5 - by };
                            assert_eq!(LineCounts::within(&map, area).count(x, y, sx, sy, len, set), direct);
                        }
                    }
                }
            }
        }
    }
}
