//! Rectangular grids of cells in the paper's coordinates.

use super::mass::Mass;
use super::state::State;

/// A cell position: x grows to the right, y upward, (0,0) is bottom-left (SEMANTICS §2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
pub struct Cell {
    /// Column, 0 at the left edge.
    pub x: u32,
    /// Row, 0 at the bottom edge.
    pub y: u32,
}

impl Cell {
    /// The cell in column `x`, row `y` (not checked against any grid).
    pub const fn new(x: u32, y: u32) -> Cell {
        Cell { x, y }
    }
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({},{})", self.x, self.y)
    }
}

/// A dense w × h grid stored row by row from y = 0 upward.
///
/// Files store rows top-down; readers and writers translate (see `format`).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid<T> {
    width: u32,
    height: u32,
    cells: Vec<T>,
}

/// A categorical map: one byte per cell.
pub type CategoricalMap = Grid<State>;
/// A mass map: four f64 masses per cell.
pub type MassMap = Grid<Mass>;

impl<T: Clone> Grid<T> {
    /// A grid with every cell set to `value`.
    pub fn filled(width: u32, height: u32, value: T) -> Grid<T> {
        Grid { width, height, cells: vec![value; width as usize * height as usize] }
    }
}

impl<T> Grid<T> {
    /// Builds a grid from cells stored bottom row first; `None` when the length is wrong.
    pub fn from_cells(width: u32, height: u32, cells: Vec<T>) -> Option<Grid<T>> {
        (cells.len() == width as usize * height as usize).then_some(Grid { width, height, cells })
    }

    /// A grid of cells counted by construction (`width × height` of them, bottom row first), as a crop's.
    pub(crate) fn from_counted(width: u32, height: u32, cells: Vec<T>) -> Grid<T> {
        debug_assert_eq!(cells.len(), width as usize * height as usize);
        Grid { width, height, cells }
    }

    /// Number of columns (cells along x).
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Number of rows (cells along y).
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of cells, width × height.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True when the grid has no cell (map readers refuse such maps).
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The linear index of a cell (bottom row first).
    pub fn index(&self, c: Cell) -> usize {
        c.y as usize * self.width as usize + c.x as usize
    }

    /// The cell at a linear index.
    pub fn cell_at(&self, index: usize) -> Cell {
        let w = self.width as usize;
        Cell::new((index % w) as u32, (index / w) as u32)
    }

    /// Whether (x, y) is a cell of the grid: 0 ≤ x < width and 0 ≤ y < height.
    pub fn contains(&self, x: i64, y: i64) -> bool {
        x >= 0 && y >= 0 && x < self.width as i64 && y < self.height as i64
    }

    /// The value of cell `c`, which must lie inside the grid (x is not checked: an x past the width reads the next row).
    pub fn get(&self, c: Cell) -> &T {
        &self.cells[self.index(c)]
    }

    /// The value of cell `c`, mutable; `c` must lie inside the grid, as for [`Grid::get`].
    pub fn get_mut(&mut self, c: Cell) -> &mut T {
        let i = self.index(c);
        &mut self.cells[i]
    }

    /// The cell at signed coordinates, if inside the grid.
    pub fn at(&self, x: i64, y: i64) -> Option<&T> {
        self.contains(x, y).then(|| self.get(Cell::new(x as u32, y as u32)))
    }

    /// All cells in linear order: bottom row first, each row left to right.
    pub fn cells(&self) -> &[T] {
        &self.cells
    }

    /// All cells, mutable, in the order of [`Grid::cells`].
    pub fn cells_mut(&mut self) -> &mut [T] {
        &mut self.cells
    }

    /// The row at height y (left to right).
    pub fn row(&self, y: u32) -> &[T] {
        let w = self.width as usize;
        &self.cells[y as usize * w..(y as usize + 1) * w]
    }

    /// Every cell position, bottom row first.
    pub fn positions(&self) -> impl Iterator<Item = Cell> + '_ {
        (0..self.height).flat_map(move |y| (0..self.width).map(move |x| Cell::new(x, y)))
    }

    /// A new grid of the same shape with `f` applied to every cell.
    pub fn map<U>(&self, f: impl Fn(&T) -> U) -> Grid<U> {
        Grid { width: self.width, height: self.height, cells: self.cells.iter().map(f).collect() }
    }
}

impl CategoricalMap {
    /// Fractions of empty, occupied, unknown and conflicting cells.
    pub fn fractions(&self) -> Fractions {
        let mut counts = [0usize; 4];
        for s in &self.cells {
            counts[s.mask() as usize] += 1;
        }
        let n = self.cells.len().max(1) as f64;
        Fractions {
            empty: counts[State::Empty.mask() as usize] as f64 / n,
            occupied: counts[State::Occupied.mask() as usize] as f64 / n,
            unknown: counts[State::Unknown.mask() as usize] as f64 / n,
            conflict: counts[State::Conflict.mask() as usize] as f64 / n,
        }
    }
}

/// Cell-state fractions of a categorical map, as the paper gives them under its tables.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Fractions {
    /// Share of cells in state e, in [0, 1] (0 for a map without cells).
    pub empty: f64,
    /// Share of cells in state o, in [0, 1].
    pub occupied: f64,
    /// Share of cells in state Θ, in [0, 1].
    pub unknown: f64,
    /// Share of cells in state ∅, in [0, 1].
    pub conflict: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bottom_left_origin() {
        let g = Grid::from_cells(3, 2, vec![0, 1, 2, 3, 4, 5]).expect("shape");
        assert_eq!(*g.get(Cell::new(0, 0)), 0);
        assert_eq!(*g.get(Cell::new(2, 1)), 5);
        assert_eq!(g.row(1), &[3, 4, 5]);
        assert_eq!(g.cell_at(4), Cell::new(1, 1));
        assert_eq!(g.at(-1, 0), None);
    }
}
