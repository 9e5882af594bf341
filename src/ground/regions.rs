//! The regions of `for each r in regions(STATES, CONNECTIVITY, max N)`: the
//! connected components of the cells whose fused state is in STATES.

use crate::ir::{Connectivity, Regions};
use crate::map::{CategoricalMap, Cell};
use std::sync::Arc;

/// One region: a connected component of at most `max` cells.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Region {
    /// The region's cells, sorted in row order (y, then x); the first is the
    /// region's anchor, the cell its instance is reported at.
    pub cells: Vec<Cell>,
    /// The cells outside the region that neighbour it (in its connectivity),
    /// inside the grid, sorted in row order.
    pub border: Vec<Cell>,
}

impl Region {
    /// The cell the region's instance is anchored at: its first cell in row order.
    pub fn anchor(&self) -> Cell {
        self.cells[0]
    }
}

/// The regions of one map, and the components too large to be regions.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Found {
    /// The regions, by anchor in row order.
    pub regions: Vec<Arc<Region>>,
    /// The sizes of the components larger than `max`, by first cell in row order.
    pub too_large: Vec<u64>,
}

/// Row order: y first, then x (the order grounding visits cells in).
pub fn row_order(c: &Cell) -> (u32, u32) {
    (c.y, c.x)
}

/// Every component of `spec` in `map`, found by one flood fill per component.
pub fn find(map: &CategoricalMap, spec: &Regions) -> Found {
    let (w, h) = (map.width() as usize, map.height() as usize);
    let index = |c: Cell| c.y as usize * w + c.x as usize;
    let mut seen = vec![false; w * h];
    let mut found = Found::default();
    let mut stack = Vec::new();
    let mut cells = Vec::new();
    for y in 0..h as u32 {
        for x in 0..w as u32 {
            let start = Cell::new(x, y);
            if seen[index(start)] || !spec.states.contains(*map.get(start)) {
                continue;
            }
            seen[index(start)] = true;
            stack.push(start);
            cells.clear();
            let mut size = 0u64;
            while let Some(c) = stack.pop() {
                size += 1;
                // Past `max` the component only needs its size.
                if size <= u64::from(spec.max) {
                    cells.push(c);
                }
                for n in neighbours(map, c, spec.connectivity) {
                    if !seen[index(n)] && spec.states.contains(*map.get(n)) {
                        seen[index(n)] = true;
                        stack.push(n);
                    }
                }
            }
            if size > u64::from(spec.max) {
                found.too_large.push(size);
                continue;
            }
            cells.sort_unstable_by_key(row_order);
            let border = border_of(map, &cells, spec.connectivity);
            found.regions.push(Arc::new(Region { cells: cells.clone(), border }));
        }
    }
    found
}

/// The region whose anchor is `c`, found from `c` alone: `None` when `c` is
/// not in STATES, not its component's first cell, or the component is larger
/// than `max`. An independent reading of [`find`] for the semantic check.
pub fn at(map: &CategoricalMap, spec: &Regions, c: Cell) -> Option<Region> {
    if !spec.states.contains(*map.get(c)) {
        return None;
    }
    let mut cells = vec![c];
    let mut members = rustc_hash::FxHashSet::from_iter([c]);
    let mut next = 0;
    while next < cells.len() {
        let here = cells[next];
        next += 1;
        for n in neighbours(map, here, spec.connectivity) {
            if !spec.states.contains(*map.get(n)) || members.contains(&n) {
                continue;
            }
            if row_order(&n) < row_order(&c) || cells.len() as u64 >= u64::from(spec.max) {
                return None;
            }
            members.insert(n);
            cells.push(n);
        }
    }
    cells.sort_unstable_by_key(row_order);
    let border = border_of(map, &cells, spec.connectivity);
    Some(Region { cells, border })
}

fn neighbours(map: &CategoricalMap, c: Cell, connectivity: Connectivity) -> impl Iterator<Item = Cell> + '_ {
    connectivity.steps().iter().filter_map(move |&(dx, dy)| {
        let (x, y) = (c.x as i64 + dx, c.y as i64 + dy);
        map.contains(x, y).then(|| Cell::new(x as u32, y as u32))
    })
}

/// The in-grid neighbours of `cells` outside them, sorted in row order.
fn border_of(map: &CategoricalMap, cells: &[Cell], connectivity: Connectivity) -> Vec<Cell> {
    let mut border: Vec<Cell> = cells
        .iter()
        .flat_map(|&c| neighbours(map, c, connectivity))
        .filter(|n| cells.binary_search_by_key(&row_order(n), row_order).is_err())
        .collect();
    border.sort_unstable_by_key(row_order);
    border.dedup();
    border
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Grid, State};

    /// Rows top first: `?` unknown, `#` occupied, `.` empty.
    fn map(rows: &[&str]) -> CategoricalMap {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        let mut cells = vec![State::Empty; (w * h) as usize];
        for (r, row) in rows.iter().enumerate() {
            for (x, ch) in row.chars().enumerate() {
                let y = h as usize - 1 - r;
                cells[y * w as usize + x] = State::from_char(ch).unwrap_or(State::Empty);
            }
        }
        Grid::from_cells(w, h, cells).expect("shape")
    }

    const UNKNOWN: crate::map::StateSet = crate::map::StateSet::single(State::Unknown);

    #[test]
    fn components_cells_and_borders() {
        // A diagonal pair: two regions in von Neumann connectivity, one in Moore.
        let m = map(&["?..", ".?.", "..."]);
        let four = Regions { states: UNKNOWN, connectivity: Connectivity::VonNeumann, max: 9 };
        let found = find(&m, &four);
        assert_eq!(found.regions.len(), 2);
        let middle = &found.regions[0];
        assert_eq!(middle.cells, vec![Cell::new(1, 1)]);
        assert_eq!(middle.border, vec![Cell::new(1, 0), Cell::new(0, 1), Cell::new(2, 1), Cell::new(1, 2)]);
        let corner = &found.regions[1];
        assert_eq!(corner.cells, vec![Cell::new(0, 2)]);
        assert_eq!(corner.border, vec![Cell::new(0, 1), Cell::new(1, 2)], "clipped to the grid");
        let eight = Regions { connectivity: Connectivity::Moore, ..four };
        let found = find(&m, &eight);
        assert_eq!(found.regions.len(), 1);
        assert_eq!(found.regions[0].cells, vec![Cell::new(1, 1), Cell::new(0, 2)]);
        assert_eq!(found.regions[0].border.len(), 7, "every other cell of the 3 × 3 map");
        // Too large: counted, not a region.
        let small = Regions { max: 1, ..eight };
        let found = find(&m, &small);
        assert!(found.regions.is_empty());
        assert_eq!(found.too_large, vec![2]);
    }

    #[test]
    fn a_region_found_from_its_anchor_alone_is_the_same() {
        let mut rng = crate::generate::rng::Rng::new(7);
        for _ in 0..200 {
            let (w, h) = (rng.range(1, 7) as u32, rng.range(1, 7) as u32);
            let cells = (0..w * h).map(|_| if rng.chance(0.5) { State::Unknown } else { State::Empty }).collect();
            let m = Grid::from_cells(w, h, cells).expect("shape");
            for connectivity in [Connectivity::VonNeumann, Connectivity::Moore] {
                let spec = Regions { states: UNKNOWN, connectivity, max: rng.range(1, 8) as u32 };
                let found = find(&m, &spec);
                let from_anchors: Vec<Region> = m.positions().filter_map(|c| at(&m, &spec, c)).collect();
                let mut by_anchor = from_anchors.clone();
                by_anchor.sort_by_key(|r| row_order(&r.anchor()));
                let regions: Vec<Region> = found.regions.iter().map(|r| (**r).clone()).collect();
                assert_eq!(regions, by_anchor);
            }
        }
    }
}
