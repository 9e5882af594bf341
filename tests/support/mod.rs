//! Shared helpers of the integration tests: an independent statement of the
//! paper's rules (SEMANTICS §4) evaluated directly, without IR or CNF, and
//! small map builders.
#![allow(dead_code)]

pub mod office;
pub mod rng;

use gridlore::map::{CategoricalMap, Grid, State};

/// A map from text rows, top row first (`.` e, `#` o, `?` Θ, `!` ∅).
pub fn map_from_rows(rows: &[&str]) -> CategoricalMap {
    let h = rows.len() as u32;
    let w = rows[0].len() as u32;
    let mut cells = Vec::new();
    for row in rows.iter().rev() {
        assert_eq!(row.len() as u32, w, "ragged test map");
        cells.extend(row.chars().map(|c| State::from_char(c).expect("map character")));
    }
    Grid::from_cells(w, h, cells).expect("shape")
}
