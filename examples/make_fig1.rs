//! Writes the paper's Figure 1 as files: the input mass maps m1 and m2
//! (Fig. 1a/b), their conjunctive fusion (Fig. 1c) and its categorical map
//! (Fig. 1d), into `examples/fig1/`. Run: `cargo run --release --example make_fig1`.
//!
//! The figure's numbers are only partly legible in the paper; the text fixes
//! these, and the rest are chosen so that the fusion categorizes to Fig. 1d:
//! - (4,0): m1(e) = 0.9, m2(o) = 0.9, fused m(∅) = 0.81 (the paper rounds to 0.8);
//! - (0,4): fused m(e) = 0.9; (3,1): fused m(o) = 0.9;
//! - (0,2) and (4,3): high Θ in only one input (m1(Θ) = 0.8, m2(Θ) = 0.7), so the
//!   fusion reduces the uncertainty (Example 2). Example 3 of the paper calls
//!   these two cells Θ after fusion, which contradicts both Example 2 and
//!   Fig. 1d (where they are e and o); Fig. 1d wins, and its Θ cells (1,3) and
//!   (2,1) carry the fused m(Θ) = 0.8 and 0.7 instead.

use gridlore::format::{write_categorical, write_mass};
use gridlore::map::{categorize, fuse, Cell, Grid, Mass, MassMap};
use std::path::Path;

/// (m1, m2) per cell as [m(∅), m(e), m(o), m(Θ)], rows top-down (y = 4 first), x = 0..4.
const CELLS: [[([f64; 4], [f64; 4]); 5]; 5] = [
    // y = 4: e e e e o
    [
        ([0.0, 0.8, 0.0, 0.2], [0.0, 0.5, 0.0, 0.5]),
        ([0.0, 0.1, 0.0, 0.9], [0.0, 0.8, 0.0, 0.2]),
        ([0.0, 0.0, 0.0, 1.0], [0.0, 0.9, 0.0, 0.1]),
        ([0.0, 0.2, 0.0, 0.8], [0.0, 0.7, 0.1, 0.2]),
        ([0.0, 0.0, 0.1, 0.9], [0.0, 0.0, 0.9, 0.1]),
    ],
    // y = 3: e Θ e e o
    [
        ([0.0, 0.3, 0.0, 0.7], [0.0, 0.8, 0.0, 0.2]),
        ([0.0, 0.2, 0.0, 0.8], [0.0, 0.0, 0.0, 1.0]),
        ([0.0, 0.1, 0.0, 0.9], [0.0, 0.9, 0.0, 0.1]),
        ([0.0, 0.0, 0.0, 1.0], [0.0, 0.8, 0.0, 0.2]),
        ([0.0, 0.0, 0.9, 0.1], [0.0, 0.0, 0.3, 0.7]),
    ],
    // y = 2: e e e e o
    [
        ([0.0, 0.2, 0.0, 0.8], [0.0, 0.9, 0.0, 0.1]),
        ([0.0, 0.6, 0.1, 0.3], [0.0, 0.7, 0.0, 0.3]),
        ([0.0, 0.8, 0.0, 0.2], [0.0, 0.6, 0.0, 0.4]),
        ([0.0, 0.7, 0.0, 0.3], [0.0, 0.8, 0.0, 0.2]),
        ([0.0, 0.0, 0.8, 0.2], [0.0, 0.1, 0.7, 0.2]),
    ],
    // y = 1: o o Θ o o
    [
        ([0.1, 0.0, 0.8, 0.1], [0.0, 0.0, 0.9, 0.1]),
        ([0.0, 0.0, 0.9, 0.1], [0.0, 0.1, 0.7, 0.2]),
        ([0.0, 0.0, 0.3, 0.7], [0.0, 0.0, 0.0, 1.0]),
        ([0.0, 0.0, 0.8, 0.2], [0.0, 0.0, 0.5, 0.5]),
        ([0.0, 0.0, 0.9, 0.1], [0.0, 0.0, 0.8, 0.2]),
    ],
    // y = 0: e e e e ∅
    [
        ([0.0, 0.9, 0.0, 0.1], [0.0, 0.8, 0.0, 0.2]),
        ([0.0, 0.8, 0.1, 0.1], [0.0, 0.9, 0.0, 0.1]),
        ([0.0, 0.9, 0.0, 0.1], [0.0, 0.7, 0.0, 0.3]),
        ([0.1, 0.8, 0.0, 0.1], [0.0, 0.8, 0.0, 0.2]),
        ([0.0, 0.9, 0.0, 0.1], [0.0, 0.0, 0.9, 0.1]),
    ],
];

fn input(which: usize) -> MassMap {
    let mut map = Grid::filled(5, 5, Mass::VACUOUS);
    for (row, cells) in CELLS.iter().enumerate() {
        for (x, pair) in cells.iter().enumerate() {
            let m = if which == 1 { pair.0 } else { pair.1 };
            *map.get_mut(Cell::new(x as u32, 4 - row as u32)) = Mass(m);
        }
    }
    map
}

fn main() -> miette::Result<()> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/fig1");
    std::fs::create_dir_all(&dir).map_err(|e| miette::miette!("{}: {e}", dir.display()))?;
    let (m1, m2) = (input(1), input(2));
    for m in [&m1, &m2] {
        for (i, cell) in m.cells().iter().enumerate() {
            cell.validate().map_err(|e| miette::miette!("cell {}: {e}", m.cell_at(i)))?;
        }
    }
    write_mass(&dir.join("m1.npy"), &m1, None)?;
    write_mass(&dir.join("m2.npy"), &m2, None)?;
    let fused = fuse([("m1.npy", m1), ("m2.npy", m2)])?.ok_or_else(|| miette::miette!("nothing fused"))?;
    write_mass(&dir.join("fused.npy"), &fused, None)?;
    write_categorical(&dir.join("fig1d.map"), &categorize(&fused), None)?;
    Ok(())
}
