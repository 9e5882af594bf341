//! Categorical conversion of a whole mass map (Eq. 8), in parallel on large maps.

use super::grid::{CategoricalMap, Grid, MassMap};
use super::state::State;
use rayon::prelude::*;

/// Every cell's state of largest mass, ties as `Mass::categorize` breaks them.
pub fn categorize(map: &MassMap) -> CategoricalMap {
    let cells: Vec<State> = if map.len() >= 1 << 16 {
        map.cells().par_iter().map(|m| m.categorize()).collect()
    } else {
        map.cells().iter().map(|m| m.categorize()).collect()
    };
    Grid::from_cells(map.width(), map.height(), cells)
        .unwrap_or_else(|| map.map(|m| m.categorize()))
}
