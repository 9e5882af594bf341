//! Synthetic office maps with known ground truth and realistic uncertainty,
//! for benchmarks and scale tests: rooms split by walls two cells thick, with
//! doors; whole rooms left unexplored (Θ), conflicts (∅) along walls where
//! laser hits disagree, and scattered unknown cells.

use crate::generate::rng::Rng;
use crate::map::{CategoricalMap, Grid, State};

/// A generated map and the truth it was made from.
pub struct Synthetic {
    /// The office as built: rooms, walls and doors, e and o cells only.
    pub truth: CategoricalMap,
    /// The truth with uncertainty inserted: unexplored rooms Θ, ∅ next to walls, scattered Θ.
    pub fused: CategoricalMap,
}

/// Shares of the generated uncertainty, as fractions of all cells.
#[derive(Clone, Copy, Debug)]
pub struct Uncertainty {
    /// Cells in unexplored regions (whole rooms), Θ.
    pub unexplored: f64,
    /// Conflicting cells, placed next to walls.
    pub conflict: f64,
    /// Single unknown cells scattered over free space.
    pub scattered: f64,
}

impl Uncertainty {
    /// About the Intel map of the paper: 28 % Θ and 10 % ∅ (38 % uncertain).
    pub const INTEL_LIKE: Uncertainty = Uncertainty { unexplored: 0.25, conflict: 0.10, scattered: 0.03 };
}

/// An office of `width × height` cells.
pub fn office(width: u32, height: u32, seed: u64, u: Uncertainty) -> Synthetic {
    let mut rng = Rng::new(seed);
    let mut truth = Grid::filled(width, height, State::Empty);
    let mut rooms = Vec::new();
    split(&mut rng, &mut truth, (0, 0, width as i64, height as i64), &mut rooms);
    frame(&mut truth);
    let mut fused = truth.clone();
    // Unexplored rooms, until the share is reached.
    let total = (width as f64) * (height as f64);
    let mut unexplored = 0.0;
    let mut order: Vec<usize> = (0..rooms.len()).collect();
    for i in (1..order.len()).rev() {
        order.swap(i, rng.range(0, i as u64) as usize);
    }
    for r in order {
        if unexplored >= u.unexplored * total {
            break;
        }
        let (x0, y0, x1, y1) = rooms[r];
        for y in y0..y1 {
            for x in x0..x1 {
                let c = crate::map::Cell::new(x as u32, y as u32);
                if *fused.get(c) != State::Unknown {
                    *fused.get_mut(c) = State::Unknown;
                    unexplored += 1.0;
                }
            }
        }
    }
    // Conflicts next to walls, among cells still observed.
    let near_wall: Vec<usize> = (0..truth.len())
        .filter(|i| {
            let c = truth.cell_at(*i);
            *fused.get(c) != State::Unknown && neighbours_occupied(&truth, c)
        })
        .collect();
    let p_conflict = (u.conflict * total / near_wall.len().max(1) as f64).min(1.0);
    for i in near_wall {
        if rng.chance(p_conflict) {
            fused.cells_mut()[i] = State::Conflict;
        }
    }
    // Scattered unknown cells over observed free space.
    for i in 0..fused.len() {
        if fused.cells()[i] == State::Empty && rng.chance(u.scattered) {
            fused.cells_mut()[i] = State::Unknown;
        }
    }
    Synthetic { truth, fused }
}

fn neighbours_occupied(map: &CategoricalMap, c: crate::map::Cell) -> bool {
    (-1i64..=1).any(|dy| (-1i64..=1).any(|dx| map.at(c.x as i64 + dx, c.y as i64 + dy) == Some(&State::Occupied)))
}

/// Splits a region into rooms by walls two cells thick, each with a door.
fn split(rng: &mut Rng, map: &mut CategoricalMap, r: (i64, i64, i64, i64), rooms: &mut Vec<(i64, i64, i64, i64)>) {
    let (x0, y0, x1, y1) = r;
    let (w, h) = (x1 - x0, y1 - y0);
    let min_room = 24;
    if w < 2 * min_room && h < 2 * min_room {
        rooms.push(r);
        return;
    }
    let vertical = if w >= 2 * min_room && h >= 2 * min_room { w >= h } else { w >= 2 * min_room };
    let door = 8;
    if vertical {
        let x = rng.range((x0 + min_room) as u64, (x1 - min_room) as u64) as i64;
        let d = rng.range((y0 + 2) as u64, (y1 - door - 2).max(y0 + 2) as u64) as i64;
        for y in y0..y1 {
            if y < d || y >= d + door {
                fill(map, x, y);
                fill(map, x + 1, y);
            }
        }
        split(rng, map, (x0, y0, x, y1), rooms);
        split(rng, map, (x + 2, y0, x1, y1), rooms);
    } else {
        let y = rng.range((y0 + min_room) as u64, (y1 - min_room) as u64) as i64;
        let d = rng.range((x0 + 2) as u64, (x1 - door - 2).max(x0 + 2) as u64) as i64;
        for x in x0..x1 {
            if x < d || x >= d + door {
                fill(map, x, y);
                fill(map, x, y + 1);
            }
        }
        split(rng, map, (x0, y0, x1, y), rooms);
        split(rng, map, (x0, y + 2, x1, y1), rooms);
    }
}

fn fill(map: &mut CategoricalMap, x: i64, y: i64) {
    if map.contains(x, y) {
        *map.get_mut(crate::map::Cell::new(x as u32, y as u32)) = State::Occupied;
    }
}

/// The building's outer wall, two cells thick.
fn frame(map: &mut CategoricalMap) {
    let (w, h) = (map.width() as i64, map.height() as i64);
    for x in 0..w {
        for y in [0, 1, h - 2, h - 1] {
            fill(map, x, y);
        }
    }
    for y in 0..h {
        for x in [0, 1, w - 2, w - 1] {
            fill(map, x, y);
        }
    }
}

/// A reproducible `size` × `size` map of valid random masses, each cell drawn
/// from its own splitmix64 stream (so cells are generated in parallel).
pub fn random_masses(size: u32, seed: u64) -> crate::map::MassMap {
    use crate::map::Mass;
    use rayon::prelude::*;
    let n = size as usize * size as usize;
    let cells: Vec<Mass> = (0..n as u64)
        .into_par_iter()
        .map(|i| {
            let mut state = i.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ seed.wrapping_mul(0xD1B5_4A32_D192_ED03);
            let mut w = [0.0f64; 4];
            for v in &mut w {
                *v = (crate::generate::rng::splitmix64(&mut state) >> 11) as f64 / (1u64 << 53) as f64 + 1e-3;
            }
            let sum: f64 = w.iter().sum();
            Mass(w.map(|v| v / sum))
        })
        .collect();
    Grid::from_cells(size, size, cells).unwrap_or_else(|| Grid::filled(size, size, Mass::VACUOUS))
}
