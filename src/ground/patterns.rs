//! Patterns and window families at a cell: which grid cells they cover.
//!
//! Windows are kept as shapes (a line, a rectangle, a stencil placement) and
//! expanded into cells only where a rule looks inside them: a wall rule with
//! 23-cell windows has 92 windows per cell, most of which are rejected by the
//! guard after a count.

use super::regions::Region;
use crate::ir::{Anchor, Direction, Family, Pattern, Pos, Program, StencilId, Turn, VarId};
use crate::map::{CategoricalMap, Cell};
use std::sync::Arc;

/// One window of a family, fully inside the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Window {
    /// `len` cells from (x, y) in steps of (sx, sy).
    Line {
        /// Column of the first cell.
        x: i64,
        /// Row of the first cell.
        y: i64,
        /// Step along x: 0 or 1.
        sx: i64,
        /// Step along y: −1, 0 or 1 ((1, −1) is the anti-diagonal).
        sy: i64,
        /// Number of cells, at least 1.
        len: u32,
    },
    /// A `w × h` rectangle with bottom-left cell (x, y).
    Rect {
        /// Column of the bottom-left cell.
        x: i64,
        /// Row of the bottom-left cell.
        y: i64,
        /// Width in cells.
        w: u32,
        /// Height in cells.
        h: u32,
    },
    /// A stencil whose bottom-left corner lies at (x, y).
    Placement {
        /// The stencil placed.
        stencil: StencilId,
        /// How it is turned.
        turn: Turn,
        /// Column of the stencil's bottom-left corner; its cell offsets are added to it.
        x: i64,
        /// Row of the stencil's bottom-left corner.
        y: i64,
    },
}

impl Window {
    /// Appends the window's cells (distinct) to `out`.
    pub fn cells_into(&self, program: &Program, out: &mut Vec<Cell>) {
        let cell = |x: i64, y: i64| Cell::new(x as u32, y as u32);
        match *self {
            Window::Line { x, y, sx, sy, len } => out.extend((0..len as i64).map(|i| cell(x + i * sx, y + i * sy))),
            Window::Rect { x, y, w, h } => {
                for dy in 0..h as i64 {
                    out.extend((0..w as i64).map(|dx| cell(x + dx, y + dy)));
                }
            }
            Window::Placement { stencil, turn, x, y } => {
                let s = &program.stencils[stencil.0 as usize];
                for g in &s.groups {
                    out.extend(g.cells.iter().map(|&c| {
                        let (dx, dy) = turn.apply(c, s.width, s.height);
                        cell(x + dx as i64, y + dy as i64)
                    }));
                }
            }
        }
    }
}

/// What the variables of a rule are bound to while one instance is grounded.
#[derive(Clone, Debug)]
pub struct Env {
    /// The cell the instance is placed at.
    pub here: Cell,
    /// Per rule variable (by [`VarId`]), the cell it is bound to; `None` while unbound or for a window variable.
    pub cells: Vec<Option<Cell>>,
    /// Per rule variable (by [`VarId`]), the window it is bound to; `None` while unbound or for a cell variable.
    pub windows: Vec<Option<Window>>,
    /// The region of a `for each` rule's instance.
    pub region: Option<Arc<Region>>,
}

impl Env {
    /// The environment at `here` with all `n_vars` variables unbound.
    pub fn new(here: Cell, n_vars: usize) -> Env {
        Env { here, cells: vec![None; n_vars], windows: vec![None; n_vars], region: None }
    }

    /// The coordinates of a position, which may lie off the grid (a shifted cell).
    pub fn coords(&self, p: Pos) -> (i64, i64) {
        let (anchor, dx, dy) = p.split();
        let c = match anchor {
            Anchor::Here => self.here,
            Anchor::Var(v) => self.cell(v),
            Anchor::First(v) => self.line_end(v, false),
            Anchor::Last(v) => self.line_end(v, true),
        };
        (c.x as i64 + i64::from(dx), c.y as i64 + i64::from(dy))
    }

    /// The cell at a position, `None` off the grid.
    pub fn at(&self, map: &CategoricalMap, p: Pos) -> Option<Cell> {
        let (x, y) = self.coords(p);
        map.contains(x, y).then(|| Cell::new(x as u32, y as u32))
    }

    /// The cell bound to `var`; `here` when it is unbound.
    pub fn cell(&self, var: VarId) -> Cell {
        self.cells[var.0 as usize].unwrap_or(self.here)
    }

    /// An end of the line window bound to `var`: its start cell, or (`last`)
    /// its final one; the instance's cell when `var` holds no line window.
    pub fn line_end(&self, var: VarId, last: bool) -> Cell {
        match self.windows[var.0 as usize] {
            Some(Window::Line { x, y, sx, sy, len }) => {
                let k = if last { len as i64 - 1 } else { 0 };
                Cell::new((x + k * sx) as u32, (y + k * sy) as u32)
            }
            _ => self.here,
        }
    }
}

fn offset(map: &CategoricalMap, (cx, cy): (i64, i64), dx: i64, dy: i64) -> Option<Cell> {
    let (x, y) = (cx + dx, cy + dy);
    map.contains(x, y).then(|| Cell::new(x as u32, y as u32))
}

/// The in-grid cells of a pattern, distinct, in a fixed order.
pub fn pattern_cells(program: &Program, map: &CategoricalMap, env: &Env, p: &Pattern) -> Vec<Cell> {
    let mut cells = Vec::new();
    let centre = (env.here.x as i64, env.here.y as i64);
    collect(program, map, env, centre, p, &mut cells, true);
    cells
}

/// The in-grid cells of a pattern, distinct, in no particular order (for counting).
pub fn pattern_cells_unordered(program: &Program, map: &CategoricalMap, env: &Env, p: &Pattern, cells: &mut Vec<Cell>) {
    cells.clear();
    let centre = (env.here.x as i64, env.here.y as i64);
    collect(program, map, env, centre, p, cells, false);
}

/// Appends the in-grid cells of `p` centred on `here` (the instance's cell,
/// or the cell of an enclosing `around`).
fn collect(
    program: &Program,
    map: &CategoricalMap,
    env: &Env,
    here: (i64, i64),
    p: &Pattern,
    cells: &mut Vec<Cell>,
    sorted: bool,
) {
    match p {
        Pattern::Here => cells.extend(offset(map, here, 0, 0)),
        Pattern::Moore(r) => {
            let r = *r as i64;
            for dy in -r..=r {
                for dx in -r..=r {
                    if (dx, dy) != (0, 0) {
                        cells.extend(offset(map, here, dx, dy));
                    }
                }
            }
        }
        Pattern::VonNeumann(r) => {
            let r = *r as i64;
            for dy in -r..=r {
                for dx in -r..=r {
                    let d = dx.abs() + dy.abs();
                    if d >= 1 && d <= r {
                        cells.extend(offset(map, here, dx, dy));
                    }
                }
            }
        }
        Pattern::Rect { w, h, dx, dy } => {
            for oy in 0..*h as i64 {
                for ox in 0..*w as i64 {
                    cells.extend(offset(map, here, *dx as i64 + ox, *dy as i64 + oy));
                }
            }
        }
        Pattern::Window(v) => {
            if let Some(w) = &env.windows[v.0 as usize] {
                w.cells_into(program, cells);
            }
        }
        Pattern::Around(inner, at) => collect(program, map, env, env.coords(*at), inner, cells, sorted),
        Pattern::Region(_) => {
            if let Some(r) = &env.region {
                cells.extend_from_slice(&r.cells);
            }
        }
        Pattern::Border(_) => {
            if let Some(r) = &env.region {
                cells.extend_from_slice(&r.border);
            }
        }
        Pattern::Group(v, g) => {
            if let Some(Window::Placement { stencil, turn, x, y }) = &env.windows[v.0 as usize] {
                let s = &program.stencils[stencil.0 as usize];
                for &c in &s.groups[g.0 as usize].cells {
                    let (dx, dy) = turn.apply(c, s.width, s.height);
                    cells.extend(offset(map, (0, 0), x + dx as i64, y + dy as i64));
                }
            }
        }
        Pattern::Except(a, b) => {
            let start = cells.len();
            collect(program, map, env, here, a, cells, sorted);
            if !sorted && **b == Pattern::Here {
                // The common `except here`, without a second list.
                if let Some(centre) = offset(map, here, 0, 0) {
                    if let Some(i) = cells[start..].iter().position(|c| *c == centre) {
                        cells.swap_remove(start + i);
                    }
                }
                return;
            }
            let mut minus = Vec::new();
            collect(program, map, env, here, b, &mut minus, sorted);
            let mut i = start;
            while i < cells.len() {
                if minus.contains(&cells[i]) {
                    cells.swap_remove(i);
                } else {
                    i += 1;
                }
            }
            if sorted {
                cells[start..].sort_unstable();
            }
        }
    }
}

/// The windows of a family through `here` that lie fully inside the grid, in a fixed order.
pub fn family_windows(program: &Program, map: &CategoricalMap, here: Cell, family: &Family) -> Vec<Window> {
    let (hx, hy) = (here.x as i64, here.y as i64);
    let mut windows = Vec::new();
    match family {
        Family::Lines { len, longest, dirs } => {
            for d in Direction::ALL.into_iter().filter(|d| dirs.contains(d)) {
                let (sx, sy) = d.step();
                let (sx, sy) = (sx as i64, sy as i64);
                // Shorter lengths first; start offsets from the farthest back to the cell itself.
                for length in *len..=(*longest).max(*len) {
                    let n = i64::from(length);
                    for k in (0..n).rev() {
                        let (x, y) = (hx - k * sx, hy - k * sy);
                        let (ex, ey) = (x + (n - 1) * sx, y + (n - 1) * sy);
                        if map.contains(x, y) && map.contains(ex, ey) {
                            windows.push(Window::Line { x, y, sx, sy, len: length });
                        }
                    }
                }
            }
        }
        Family::Rects { w, h, rotations } => {
            // The w × h windows, then (turned) the h × w ones.
            let sizes: &[(u32, u32)] = if *rotations { &[(*w, *h), (*h, *w)] } else { &[(*w, *h)] };
            for &(w, h) in sizes {
                for oy in 0..h as i64 {
                    for ox in 0..w as i64 {
                        let (x, y) = (hx - ox, hy - oy);
                        if map.contains(x, y) && map.contains(x + w as i64 - 1, y + h as i64 - 1) {
                            windows.push(Window::Rect { x, y, w, h });
                        }
                    }
                }
            }
        }
        Family::Placements { stencil, on, turns, .. } => {
            let s = &program.stencils[stencil.0 as usize];
            for &turn in turns {
                let all: Vec<(i32, i32)> =
                    (0..s.groups.len()).flat_map(|g| s.turned_cells(crate::ir::GroupId(g as u32), turn)).collect();
                let mut anchors: Vec<(i32, i32)> = match on {
                    Some(g) => s.turned_cells(*g, turn),
                    None => all.clone(),
                };
                anchors.sort_unstable_by_key(|(dx, dy)| (*dy, *dx));
                anchors.dedup();
                for (ax, ay) in anchors {
                    let (x, y) = (hx - ax as i64, hy - ay as i64);
                    if all.iter().all(|(dx, dy)| map.contains(x + *dx as i64, y + *dy as i64)) {
                        windows.push(Window::Placement { stencil: *stencil, turn, x, y });
                    }
                }
            }
        }
    }
    windows
}
