//! How a map is cut into tiles, and what of the map each tile reads.

use crate::ir::Program;
use crate::map::{Cell, Rect};

/// Cells added to twice the reach around each tile's anchors, so that small
/// components lying across a tile border are solved by the tile, not handed on.
pub const MARGIN: u32 = 16;

/// `--tile auto` derives maps of fewer cells whole (the generated 569 × 567 office was 1.3 times
/// slower in tiles, the Intel map no faster: docs/BENCHMARKS.md, "Tiles").
pub const AUTO_MIN_CELLS: u64 = 1_000_000;

/// The smallest tile side `--tile auto` takes: below it the halos ground twice outweigh the gain.
pub const AUTO_MIN_SIDE: u32 = 256;

/// The largest tile side `--tile auto` takes: on the 4000² generated office (two threads, medians
/// of 3) sides from 334 to 1000 took 25.5–28.0 s and 2000 took 30.2 s with 2.3 GB instead of 0.7 GB;
/// beyond a million cells a window's halo is under 10 % of it and a larger tile buys only memory,
/// whose first touch costs time (docs/BENCHMARKS.md, "Second round").
pub const AUTO_MAX_SIDE: u32 = 1024;

/// What a tile costs beyond its window's cells in the model of [`Plan::balanced`] (setting up
/// its grounding and solvers, writing its core), in cells.
pub const TILE_OVERHEAD_CELLS: u64 = 16_384;

/// Tiles of `tile × tile` cells over a `width × height` map (the last row and
/// column of tiles may be smaller), numbered in row order from the bottom left.
///
/// Around its **core** a tile grounds every op anchored within `halo` cells
/// (its **anchors**) over a **window** `reach` cells wider still, which holds
/// every cell those ops read. A component of that grounding whose cells all lie
/// within `halo − reach` of the core (the tile's **settled** area) is a whole
/// component of the map: every op that reads one of its cells is anchored
/// within `reach` of it, so inside the anchors, and was ground.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Plan {
    /// Columns of the map.
    pub width: u32,
    /// Rows of the map.
    pub height: u32,
    /// Side of a tile's core, in cells.
    pub tile: u32,
    /// The program's reach ([`Program::reach`]).
    pub reach: u32,
    /// How far around its core a tile grounds ops: twice the reach and a margin.
    pub halo: u32,
}

/// Why a map cannot be derived tile by tile.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum PlanError {
    /// A rule ranges over `regions(...)`: a region may extend across any number of tiles.
    #[error("the program cannot be derived tile by tile: rule `{rule}` ranges over regions, which may extend anywhere on the map")]
    #[diagnostic(
        code(gridlore::tile::unbounded),
        help("solve without --tile, or write the rule over a neighbourhood or window instead of `for each` region")
    )]
    Unbounded {
        /// The first such rule.
        rule: String,
    },
    /// `--tile 0`.
    #[error("a tile must be at least one cell wide, not {tile}")]
    #[diagnostic(code(gridlore::tile::size), help("give the tile side in cells, e.g. --tile 2048"))]
    Size {
        /// The side given.
        tile: u32,
    },
}

impl Plan {
    /// The tiles of a program over a `width × height` map.
    ///
    /// # Errors
    /// [`PlanError::Unbounded`] for a program with a rule over regions; [`PlanError::Size`] for `tile` 0.
    pub fn new(program: &Program, width: u32, height: u32, tile: u32) -> Result<Plan, PlanError> {
        Plan::with_margin(program, width, height, tile, MARGIN)
    }

    /// [`Plan::new`] with another margin: 0 hands every component that reaches past
    /// twice the reach from a core to the second pass (what tests want to exercise).
    ///
    /// # Errors
    /// Those of [`Plan::new`].
    pub fn with_margin(program: &Program, width: u32, height: u32, tile: u32, margin: u32) -> Result<Plan, PlanError> {
        if tile == 0 {
            return Err(PlanError::Size { tile });
        }
        let Some(reach) = program.reach().radius() else {
            let rule = program.rules.iter().find(|r| r.reach(program).radius().is_none());
            return Err(PlanError::Unbounded { rule: rule.map(|r| r.name.clone()).unwrap_or_default() });
        };
        Ok(Plan { width, height, tile, reach, halo: 2 * reach + margin })
    }

    /// The plan of `--tile auto` on `threads` threads within `memory` bytes: the tile side whose
    /// tiles take the least time, in a model where a tile costs the cells of its window plus
    /// [`TILE_OVERHEAD_CELLS`] and tiles run as many at a time as
    /// [`tiles_in_flight`](super::tiles_in_flight) lets, each batch as long as its largest (as
    /// [`derive_tiles`](super::derive_tiles) runs them). Sides tried: those that cut the width or
    /// the height into equal parts, from [`AUTO_MIN_SIDE`] to [`AUTO_MAX_SIDE`], of which one tile
    /// fits in memory.
    /// `None`: derive the map whole, below [`AUTO_MIN_CELLS`] or on one thread when the whole
    /// map fits in memory (at [`TILE_BYTES_PER_CELL`](super::TILE_BYTES_PER_CELL) a cell), where
    /// tiles only ground their halos again.
    ///
    /// # Errors
    /// Those of [`Plan::new`].
    pub fn balanced(
        program: &Program,
        width: u32,
        height: u32,
        threads: usize,
        memory: Option<u64>,
    ) -> Result<Option<Plan>, PlanError> {
        let whole = Plan::new(program, width, height, width.max(height).max(1))?;
        let cells = u64::from(width) * u64::from(height);
        let whole_fits = memory.is_none_or(|limit| cells.saturating_mul(super::TILE_BYTES_PER_CELL) <= limit);
        if cells < AUTO_MIN_CELLS || (threads <= 1 && whole_fits) {
            return Ok(None);
        }
        let cost = |plan: &Plan| -> Option<u64> {
            let batch = super::tiles_in_flight(plan, threads, memory).ok()?;
            Some(plan.modelled_cost(batch))
        };
        let parts = |n: u32| (1..=n.div_ceil(AUTO_MIN_SIDE)).map(move |k| n.div_ceil(k));
        let mut sides: Vec<u32> =
            parts(width).chain(parts(height)).filter(|s| (AUTO_MIN_SIDE..=AUTO_MAX_SIDE).contains(s)).collect();
        // Larger sides first: of equal costs, the one with fewer tiles wins.
        sides.sort_unstable_by(|a, b| b.cmp(a));
        sides.dedup();
        let costed = sides.into_iter().filter_map(|tile| {
            let plan = Plan { tile, ..whole };
            cost(&plan).map(|c| (c, plan))
        });
        // `min_by_key` keeps the first of equal costs. When no side from AUTO_MIN_SIDE up fits
        // the memory, the largest that does (or, if none, one whose run reports the shortfall).
        let fallback = || {
            let side = memory.and_then(|limit| super::largest_fitting_side(&whole, limit));
            Plan { tile: side.unwrap_or(AUTO_MIN_SIDE), ..whole }
        };
        Ok(Some(costed.min_by_key(|(c, _)| *c).map_or_else(fallback, |(_, plan)| plan)))
    }

    /// The time [`Plan::balanced`] models for these tiles run `batch` at a time: per batch, its
    /// largest window's cells plus [`TILE_OVERHEAD_CELLS`].
    fn modelled_cost(&self, batch: usize) -> u64 {
        let tiles: Vec<u64> = (0..self.len()).map(|k| self.window(k).len() as u64 + TILE_OVERHEAD_CELLS).collect();
        tiles.chunks(batch.max(1)).map(|b| b.iter().copied().max().unwrap_or(0)).sum()
    }

    fn columns(&self) -> u32 {
        self.width.div_ceil(self.tile)
    }

    /// Number of tiles.
    pub fn len(&self) -> usize {
        self.columns() as usize * self.height.div_ceil(self.tile) as usize
    }

    /// True for an empty map.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The core of tile `k`: the cells it owns.
    pub fn core(&self, k: usize) -> Rect {
        let (col, row) = (k as u32 % self.columns(), k as u32 / self.columns());
        let (x0, y0) = (col * self.tile, row * self.tile);
        Rect { x0, y0, w: self.tile.min(self.width - x0), h: self.tile.min(self.height - y0) }
    }

    /// The tile whose core holds `c`.
    pub fn tile_of(&self, c: Cell) -> usize {
        (c.y / self.tile * self.columns() + c.x / self.tile) as usize
    }

    /// Where tile `k` anchors the ops it grounds.
    pub fn anchors(&self, k: usize) -> Rect {
        self.core(k).grown(self.halo, self.width, self.height)
    }

    /// The cells tile `k` reads.
    pub fn window(&self, k: usize) -> Rect {
        self.core(k).grown(self.halo + self.reach, self.width, self.height)
    }

    /// Where the components tile `k` finds are whole.
    pub fn settled(&self, k: usize) -> Rect {
        self.core(k).grown(self.halo - self.reach, self.width, self.height)
    }

    /// The linear index of a cell of the map.
    pub fn index(&self, c: Cell) -> u64 {
        u64::from(c.y) * u64::from(self.width) + u64::from(c.x)
    }

    /// The cell of a linear index.
    pub fn cell(&self, i: u64) -> Cell {
        Cell::new((i % u64::from(self.width)) as u32, (i / u64::from(self.width)) as u32)
    }

    /// Whether the first pass solves the component of these cells (linear indices,
    /// ascending): the tile that owns its first cell found it whole.
    pub fn solved_by_a_tile(&self, cells: &[u64]) -> bool {
        let Some(&first) = cells.first() else { return false };
        let settled = self.settled(self.tile_of(self.cell(first)));
        cells.iter().all(|&i| settled.contains(self.cell(i)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_cover_the_map_once_and_grow_clipped() {
        let program = crate::check::analyse(crate::OFFICE_RULES, &[]).unwrap().program;
        let plan = Plan::new(&program, 23, 10, 8).unwrap();
        assert_eq!(plan.len(), 3 * 2);
        let mut owner = vec![usize::MAX; 230];
        for k in 0..plan.len() {
            let core = plan.core(k);
            for y in core.y0..core.y0 + core.h {
                for x in core.x0..core.x0 + core.w {
                    let i = plan.index(Cell::new(x, y)) as usize;
                    assert_eq!(owner[i], usize::MAX, "({x},{y}) in two tiles");
                    owner[i] = k;
                    assert_eq!(plan.tile_of(Cell::new(x, y)), k);
                }
            }
            assert_eq!(plan.window(k), Rect::all(23, 10), "halo {} covers the small map", plan.halo);
        }
        assert!(owner.iter().all(|&k| k != usize::MAX));
        assert_eq!(plan.core(5), Rect { x0: 16, y0: 8, w: 7, h: 2 });
        assert!(Plan::new(&program, 5, 5, 0).is_err());
    }

    #[test]
    fn auto_tiles_balance_the_threads_within_memory() {
        let program = crate::check::analyse(crate::OFFICE_RULES, &[]).unwrap().program;
        // Small maps, and one thread where the map fits, are derived whole.
        assert_eq!(Plan::balanced(&program, 585, 581, 2, None).unwrap(), None);
        assert_eq!(Plan::balanced(&program, 1706, 979, 1, None).unwrap(), None);
        // The 1706 × 979 office on two threads: four tiles, two at a time, a large and a thin one
        // each (two tiles of 1024 and 682 columns would leave one thread idle a third of the time).
        let plan = Plan::balanced(&program, 1706, 979, 2, None).unwrap().expect("tiles");
        assert_eq!((plan.tile, plan.len()), (853, 4));
        // No side from 256 up costs less in the model, which counts every window's cells.
        let cost = |tile: u32| Plan { tile, ..plan }.modelled_cost(2);
        assert!((AUTO_MIN_SIDE..=AUTO_MAX_SIDE).all(|t| cost(t) >= cost(853)));
        // A larger map: no side above AUTO_MAX_SIDE, though 2000 costs less in the model.
        let large = Plan::balanced(&program, 4000, 4000, 2, None).unwrap().expect("tiles");
        assert_eq!((large.tile, large.len()), (1000, 16));
        let cost = |tile: u32| Plan { tile, ..large }.modelled_cost(2);
        assert!(cost(2000) < cost(1000));
        // A memory limit of two small tiles takes a side of which two fit; one thread, a map that
        // does not fit whole: tiles one at a time.
        let limit = 2 * 700 * 700 * super::super::TILE_BYTES_PER_CELL;
        let small = Plan::balanced(&program, 4000, 4000, 2, Some(limit)).unwrap().expect("tiles");
        assert_eq!(super::super::tiles_in_flight(&small, 2, Some(limit)).unwrap(), 2);
        let one = Plan::balanced(&program, 4000, 4000, 1, Some(limit)).unwrap().expect("tiles");
        assert!((one.tile + 2 * (one.halo + one.reach)).pow(2) as u64 * super::super::TILE_BYTES_PER_CELL <= limit);
        // A limit below one tile of AUTO_MIN_SIDE: the largest side that fits.
        let tight = 150 * 150 * super::super::TILE_BYTES_PER_CELL;
        let fitted = Plan::balanced(&program, 4000, 4000, 2, Some(tight)).unwrap().expect("tiles");
        assert_eq!(Some(fitted.tile), super::super::largest_fitting_side(&fitted, tight));
        assert_eq!(super::super::tiles_in_flight(&fitted, 2, Some(tight)).unwrap(), 1);
        // Rules over regions cannot be tiled at all.
        let regions = "rule pocket weight 1 {\n  for each r in regions(uncertain, vonneumann, max 4)\n  then all(n in r: cell(n) is empty)\n}\n";
        let regions = crate::check::analyse(regions, &[]).unwrap().program;
        assert!(matches!(Plan::balanced(&regions, 2000, 2000, 2, None), Err(PlanError::Unbounded { .. })));
    }
}
