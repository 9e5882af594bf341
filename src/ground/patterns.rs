//! Patterns and window families at a cell: which grid cells they cover.

use crate::check::ir::{Direction, Family, Pattern, Program, StencilId, VarId};
use crate::map::{CategoricalMap, Cell};

/// One window of a family: its cells and, for stencil placements, where the stencil lies.
#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    pub cells: Vec<Cell>,
    pub placement: Option<(StencilId, i64, i64)>,
}

/// What the variables of a rule are bound to while one instance is grounded.
#[derive(Clone, Debug)]
pub struct Env {
    pub here: Cell,
    pub cells: Vec<Option<Cell>>,
    pub windows: Vec<Option<Window>>,
}

impl Env {
    pub fn new(here: Cell, n_vars: usize) -> Env {
        Env {
            here,
            cells: vec![None; n_vars],
            windows: vec![None; n_vars],
        }
    }

    pub fn cell(&self, var: VarId) -> Cell {
        self.cells[var.0 as usize].unwrap_or(self.here)
    }

    fn window(&self, var: VarId) -> Option<&Window> {
        self.windows[var.0 as usize].as_ref()
    }
}

fn offset(map: &CategoricalMap, c: Cell, dx: i64, dy: i64) -> Option<Cell> {
    let (x, y) = (c.x as i64 + dx, c.y as i64 + dy);
    map.contains(x, y).then(|| Cell::new(x as u32, y as u32))
}

/// The in-grid cells of a pattern, sorted and distinct.
pub fn pattern_cells(program: &Program, map: &CategoricalMap, env: &Env, p: &Pattern) -> Vec<Cell> {
    let here = env.here;
    let mut cells = Vec::new();
    match p {
        Pattern::Here => cells.push(here),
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
            if let Some(w) = env.window(*v) {
                cells.extend_from_slice(&w.cells);
            }
        }
        Pattern::Group(v, g) => {
            if let Some(Window {
                placement: Some((s, x0, y0)),
                ..
            }) = env.window(*v)
            {
                let group = &program.stencils[s.0 as usize].groups[g.0 as usize];
                for (dx, dy) in &group.cells {
                    let (x, y) = (x0 + *dx as i64, y0 + *dy as i64);
                    if map.contains(x, y) {
                        cells.push(Cell::new(x as u32, y as u32));
                    }
                }
            }
        }
        Pattern::Except(a, b) => {
            let minus = pattern_cells(program, map, env, b);
            cells = pattern_cells(program, map, env, a);
            cells.retain(|c| minus.binary_search(c).is_err());
        }
    }
    cells.sort_unstable();
    cells.dedup();
    cells
}

/// The windows of a family through `here` that lie fully inside the grid, in a fixed order.
pub fn family_windows(
    program: &Program,
    map: &CategoricalMap,
    here: Cell,
    family: &Family,
) -> Vec<Window> {
    let mut windows = Vec::new();
    match family {
        Family::Lines { len, dirs } => {
            let len = *len as i64;
            for d in Direction::ALL.into_iter().filter(|d| dirs.contains(d)) {
                let (sx, sy) = d.step();
                let (sx, sy) = (sx as i64, sy as i64);
                // Start offsets from the farthest back to the cell itself.
                for k in (0..len).rev() {
                    let cells: Option<Vec<Cell>> = (0..len)
                        .map(|i| offset(map, here, (i - k) * sx, (i - k) * sy))
                        .collect();
                    if let Some(mut cells) = cells {
                        cells.sort_unstable();
                        windows.push(Window {
                            cells,
                            placement: None,
                        });
                    }
                }
            }
        }
        Family::Rects { w, h } => {
            for oy in 0..*h as i64 {
                for ox in 0..*w as i64 {
                    let cells: Option<Vec<Cell>> = (0..*h as i64)
                        .flat_map(|y| (0..*w as i64).map(move |x| (x, y)))
                        .map(|(x, y)| offset(map, here, x - ox, y - oy))
                        .collect();
                    if let Some(mut cells) = cells {
                        cells.sort_unstable();
                        windows.push(Window {
                            cells,
                            placement: None,
                        });
                    }
                }
            }
        }
        Family::Placements { stencil, on } => {
            let s = &program.stencils[stencil.0 as usize];
            let mut anchors: Vec<(i32, i32)> = match on {
                Some(g) => s.groups[g.0 as usize].cells.clone(),
                None => s
                    .groups
                    .iter()
                    .flat_map(|g| g.cells.iter().copied())
                    .collect(),
            };
            anchors.sort_unstable_by_key(|(dx, dy)| (*dy, *dx));
            anchors.dedup();
            for (ax, ay) in anchors {
                let (x0, y0) = (here.x as i64 - ax as i64, here.y as i64 - ay as i64);
                let cells: Option<Vec<Cell>> = s
                    .groups
                    .iter()
                    .flat_map(|g| g.cells.iter())
                    .map(|(dx, dy)| {
                        let (x, y) = (x0 + *dx as i64, y0 + *dy as i64);
                        map.contains(x, y).then(|| Cell::new(x as u32, y as u32))
                    })
                    .collect();
                if let Some(mut cells) = cells {
                    cells.sort_unstable();
                    cells.dedup();
                    windows.push(Window {
                        cells,
                        placement: Some((*stencil, x0, y0)),
                    });
                }
            }
        }
    }
    windows
}
