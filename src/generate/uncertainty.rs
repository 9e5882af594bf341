//! Seeded insertion of uncertainty into a ground-truth map (Section 6.2):
//! single cells and small adjacent areas become Θ or ∅. Areas start more
//! often on the floor next to walls, and uncertain cells at a wall (the wall
//! cells and the floor touching them, where real measurements conflict
//! through sensor noise) are more likely ∅, so that ∅ is more frequent than
//! Θ overall.

use crate::generate::rng::Xoshiro256;
use crate::map::{CategoricalMap, Cell, State};

/// The paper's three settings: about 5 %, 15 % and 25 % of all cells.
pub const LEVELS: [f64; 3] = [0.05, 0.15, 0.25];

/// How uncertainty is inserted. The defaults reproduce the input columns of
/// the paper's Table 2: ∅ about three to five times as frequent as Θ, and
/// the occupied fraction falling with the level only in proportion to the
/// walls' share of the map (the paper's mean o: 21.6, 19.6, 17.4 % at 5, 15,
/// 25 %), which means wall cells are hit about as often as floor cells.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Fraction of all cells to make uncertain (rounded to whole cells).
    pub fraction: f64,
    /// Relative chance of a floor cell next to a wall ([`wall_front`]) to
    /// start an uncertain area; every other cell has weight 1.
    pub wall_front_weight: f64,
    /// Probability that an uncertain cell at a wall ([`near_wall`]) is ∅ (else Θ).
    pub conflict_near_wall: f64,
    /// Probability that an uncertain cell away from walls is ∅ (else Θ).
    pub conflict_elsewhere: f64,
    /// Probability that an area is a single cell.
    pub single_cell_share: f64,
    /// Largest number of cells in one area.
    pub max_area: usize,
}

impl Params {
    /// The default settings (those of the paper's Table 2) with `fraction` of all cells to make uncertain.
    pub fn with_fraction(fraction: f64) -> Params {
        Params {
            fraction,
            wall_front_weight: 3.0,
            conflict_near_wall: 0.92,
            conflict_elsewhere: 0.6,
            single_cell_share: 0.4,
            max_area: 6,
        }
    }
}

/// True when the cell is a wall cell or touches one (N8) in the ground truth.
pub fn near_wall(truth: &CategoricalMap, c: Cell) -> bool {
    let (x, y) = (c.x as i64, c.y as i64);
    (-1..=1).any(|dy| (-1..=1).any(|dx| truth.at(x + dx, y + dy) == Some(&State::Occupied)))
}

/// True for a floor cell next to a wall: empty in the ground truth with an
/// occupied N8 neighbour. The paper's "grid cells next to walls"; weighting
/// the wall cells themselves as well would hit walls out of proportion
/// (the occupied fraction would fall to 14.8 % at 25 %, the paper's 17.4 %).
pub fn wall_front(truth: &CategoricalMap, c: Cell) -> bool {
    *truth.get(c) == State::Empty && near_wall(truth, c)
}

/// The number of cells [`insert`] makes uncertain: `round(fraction · cells)`,
/// at most the number of fixed (e or o) ground-truth cells.
pub fn target_count(truth: &CategoricalMap, fraction: f64) -> usize {
    let fixed = truth.cells().iter().filter(|s| s.is_fixed()).count();
    let wanted = (fraction.clamp(0.0, 1.0) * truth.len() as f64).round() as usize;
    wanted.min(fixed)
}

/// A fused map Y: `truth` with exactly [`target_count`] of its fixed cells
/// replaced by Θ or ∅. The same `truth`, `params` and `seed` give the same map
/// on every platform.
pub fn insert(truth: &CategoricalMap, params: &Params, seed: u64) -> CategoricalMap {
    let mut rng = Xoshiro256::seed_from_u64(seed);
    let mut y = truth.clone();
    let target = target_count(truth, params.fraction);
    let near: Vec<bool> = truth.positions().map(|c| near_wall(truth, c)).collect();
    // `wall_front`, from `near` without scanning the neighbourhoods again.
    let front: Vec<bool> = near.iter().zip(truth.cells()).map(|(&n, &s)| n && s == State::Empty).collect();

    // Weighted random order of area seeds without replacement
    // (Efraimidis–Spirakis: key u^(1/w), largest first), O(n log n).
    let mut order: Vec<(f64, usize)> = (0..truth.len())
        .filter(|&i| truth.cells()[i].is_fixed())
        .map(|i| {
            let w = if front[i] { params.wall_front_weight } else { 1.0 };
            (rng.next_f64().powf(1.0 / w.max(f64::MIN_POSITIVE)), i)
        })
        .collect();
    order.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));

    let mut placed = 0;
    for &(_, start) in &order {
        if placed == target {
            break;
        }
        if !y.cells()[start].is_fixed() {
            continue;
        }
        let size = if rng.chance(params.single_cell_share) { 1 } else { 2 + rng.index(params.max_area.max(2) - 1) };
        let area = grow_area(&y, start, size.min(target - placed), &mut rng);
        for i in area {
            let p = if near[i] { params.conflict_near_wall } else { params.conflict_elsewhere };
            y.cells_mut()[i] = if rng.chance(p) { State::Conflict } else { State::Unknown };
            placed += 1;
        }
    }
    y
}

/// Up to `size` N4-connected still-fixed cells of `y` grown at random from `start`.
fn grow_area(y: &CategoricalMap, start: usize, size: usize, rng: &mut Xoshiro256) -> Vec<usize> {
    let mut area = vec![start];
    let mut frontier: Vec<usize> = Vec::new();
    let mut last = start;
    while area.len() < size {
        let c = y.cell_at(last);
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let (nx, ny) = (c.x as i64 + dx, c.y as i64 + dy);
            if let Some(s) = y.at(nx, ny) {
                let n = y.index(Cell::new(nx as u32, ny as u32));
                if s.is_fixed() && !area.contains(&n) && !frontier.contains(&n) {
                    frontier.push(n);
                }
            }
        }
        if frontier.is_empty() {
            break;
        }
        last = frontier.swap_remove(rng.index(frontier.len()));
        area.push(last);
    }
    area
}
