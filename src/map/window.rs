//! Rectangles of a map and where a tiled derivation reads them from: a map in
//! memory, or a file read a window at a time ([`MapSource`]).

use super::evidence::Evidence;
use super::grid::{CategoricalMap, Cell, Grid};

/// A rectangle of cells: columns `x0 .. x0 + w`, rows `y0 .. y0 + h` (y upward, as [`Cell`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct Rect {
    /// First column.
    pub x0: u32,
    /// First row (the bottom one).
    pub y0: u32,
    /// Columns.
    pub w: u32,
    /// Rows.
    pub h: u32,
}

impl Rect {
    /// The whole of a `width × height` map.
    pub const fn all(width: u32, height: u32) -> Rect {
        Rect { x0: 0, y0: 0, w: width, h: height }
    }

    /// Cells in the rectangle.
    pub fn len(&self) -> usize {
        self.w as usize * self.h as usize
    }

    /// True for a rectangle without cells.
    pub fn is_empty(&self) -> bool {
        self.w == 0 || self.h == 0
    }

    /// Whether `c` lies inside.
    pub fn contains(&self, c: Cell) -> bool {
        c.x >= self.x0 && c.y >= self.y0 && c.x - self.x0 < self.w && c.y - self.y0 < self.h
    }

    /// The rectangle grown by `by` cells on every side, clipped to a `width × height` map.
    pub fn grown(&self, by: u32, width: u32, height: u32) -> Rect {
        let x0 = self.x0.saturating_sub(by);
        let y0 = self.y0.saturating_sub(by);
        let x1 = (self.x0 + self.w).saturating_add(by).min(width);
        let y1 = (self.y0 + self.h).saturating_add(by).min(height);
        Rect { x0, y0, w: x1 - x0, h: y1 - y0 }
    }

    /// The smallest rectangle holding both.
    pub fn union(&self, other: &Rect) -> Rect {
        let x0 = self.x0.min(other.x0);
        let y0 = self.y0.min(other.y0);
        let x1 = (self.x0 + self.w).max(other.x0 + other.w);
        let y1 = (self.y0 + self.h).max(other.y0 + other.h);
        Rect { x0, y0, w: x1 - x0, h: y1 - y0 }
    }

    /// A cell of the rectangle, given in the rectangle's own coordinates, in the map's.
    pub fn to_map(&self, local: Cell) -> Cell {
        Cell::new(self.x0 + local.x, self.y0 + local.y)
    }

    /// A cell of the map in the rectangle's own coordinates (it must lie inside).
    pub fn to_local(&self, c: Cell) -> Cell {
        debug_assert!(self.contains(c));
        Cell::new(c.x - self.x0, c.y - self.y0)
    }
}

impl std::fmt::Display for Rect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}×{} at ({},{})", self.w, self.h, self.x0, self.y0)
    }
}

impl<T: Clone> Grid<T> {
    /// The cells of `r` as a grid of their own (`r` must lie inside the grid).
    pub fn crop(&self, r: Rect) -> Grid<T> {
        let mut cells = Vec::with_capacity(r.len());
        for y in r.y0..r.y0 + r.h {
            let row = self.row(y);
            cells.extend_from_slice(&row[r.x0 as usize..(r.x0 + r.w) as usize]);
        }
        Grid::from_counted(r.w, r.h, cells)
    }

    /// Writes `part` into the grid with its cell (0, 0) at `at`.
    pub fn paste(&mut self, at: Cell, part: &Grid<T>) {
        let w = self.width() as usize;
        for y in 0..part.height() {
            let start = (at.y + y) as usize * w + at.x as usize;
            self.cells_mut()[start..start + part.width() as usize].clone_from_slice(part.row(y));
        }
    }
}

/// The fused states of a rectangle of a map, with their masses if the map has any.
#[derive(Clone, Debug)]
pub struct Window {
    /// The rectangle's cells as a map of their own: its cell (0, 0) is the rectangle's (x0, y0).
    pub map: CategoricalMap,
    /// Their quantised masses, for a mass map.
    pub evidence: Option<Evidence>,
}

/// Where a tiled derivation reads the fused map from, a window at a time, so
/// that a map larger than memory is never whole in it.
pub trait MapSource: Sync {
    /// Columns of the whole map.
    fn width(&self) -> u32;
    /// Rows of the whole map.
    fn height(&self) -> u32;
    /// The cells of `r` (inside the map), validated.
    ///
    /// # Errors
    /// A file that cannot be read there, or a cell that is not a valid state or mass function
    /// (the message names the file and the cell).
    fn window(&self, r: Rect) -> Result<Window, crate::format::FormatError>;

    /// The whole map and its masses, when they are in memory (then checks that judge every
    /// cell of the map, and explanations of a hard rule's violations, can read it).
    fn whole(&self) -> Option<(&CategoricalMap, Option<&Evidence>)> {
        None
    }
}

/// A map in memory as a [`MapSource`].
pub struct InMemory<'a> {
    /// The fused map.
    pub map: &'a CategoricalMap,
    /// Its masses, for a mass map.
    pub evidence: Option<&'a Evidence>,
}

impl MapSource for InMemory<'_> {
    fn width(&self) -> u32 {
        self.map.width()
    }

    fn height(&self) -> u32 {
        self.map.height()
    }

    fn window(&self, r: Rect) -> Result<Window, crate::format::FormatError> {
        Ok(Window { map: self.map.crop(r), evidence: self.evidence.map(|e| e.crop(r)) })
    }

    fn whole(&self) -> Option<(&CategoricalMap, Option<&Evidence>)> {
        Some((self.map, self.evidence))
    }
}

impl Evidence {
    /// The masses of the cells of `r` (inside the map), as their own grid.
    pub fn crop(&self, r: Rect) -> Evidence {
        Evidence::from_grid(self.grid().crop(r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::State;

    #[test]
    fn crop_and_paste_are_inverse_and_grown_clips_to_the_map() {
        let cells = (0..35).map(|i| [State::Empty, State::Occupied, State::Unknown, State::Conflict][i % 4]).collect();
        let map = Grid::from_cells(7, 5, cells).unwrap();
        let r = Rect { x0: 2, y0: 1, w: 3, h: 2 };
        let part = map.crop(r);
        assert_eq!(part.get(Cell::new(0, 0)), map.get(Cell::new(2, 1)));
        assert_eq!(part.get(Cell::new(2, 1)), map.get(Cell::new(4, 2)));
        let mut blank = Grid::filled(7, 5, State::Empty);
        blank.paste(Cell::new(2, 1), &part);
        for c in map.positions() {
            let want = if r.contains(c) { map.get(c) } else { &State::Empty };
            assert_eq!(blank.get(c), want, "{c}");
        }
        assert_eq!(r.grown(1, 7, 5), Rect { x0: 1, y0: 0, w: 5, h: 4 });
        assert_eq!(r.grown(9, 7, 5), Rect::all(7, 5));
        assert_eq!(r.to_local(r.to_map(Cell::new(1, 1))), Cell::new(1, 1));
        assert!(!r.contains(Cell::new(5, 1)) && r.contains(Cell::new(4, 2)));
    }
}
