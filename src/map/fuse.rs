//! Fusion of mass maps with the conjunctive rule (Eq. 4/5), cell by cell.

use super::grid::MassMap;
use rayon::prelude::*;
use std::path::PathBuf;

/// Below this many cells the work is too small to share between threads.
const PARALLEL_CELLS: usize = 1 << 16;

/// Two maps of different size cannot be fused.
#[derive(Debug, Clone, PartialEq, thiserror::Error, miette::Diagnostic)]
#[error(
    "cannot fuse `{}` ({}×{} cells) with `{}` ({}×{} cells): the sizes differ",
    first.display(), first_size.0, first_size.1, other.display(), other_size.0, other_size.1
)]
#[diagnostic(code(gridlore::map::fuse_shape), help("fused maps must cover the same grid, cell for cell"))]
pub struct ShapeMismatch {
    /// Name (usually the file) of the first map added, whose size every later map must have.
    pub first: PathBuf,
    /// Size of the first map as `(width, height)`, in cells.
    pub first_size: (u32, u32),
    /// Name of the map whose size differs.
    pub other: PathBuf,
    /// Size of that map as `(width, height)`, in cells.
    pub other_size: (u32, u32),
}

/// Combines `other` into `acc` cell by cell: acc ← acc ⊗ other.
/// The caller has checked that the shapes agree.
fn combine_into(acc: &mut MassMap, other: &MassMap) {
    let cells = acc.cells_mut();
    if cells.len() >= PARALLEL_CELLS {
        cells
            .par_chunks_mut(4096)
            .zip(other.cells().par_chunks(4096))
            .for_each(|(a, b)| a.iter_mut().zip(b).for_each(|(a, b)| *a = a.combine(b)));
    } else {
        cells.iter_mut().zip(other.cells()).for_each(|(a, b)| *a = a.combine(b));
    }
}

/// Fuses maps one at a time, so that only two are in memory at once.
/// Each map is named (usually by its file) for error messages.
#[derive(Debug, Default)]
pub struct Fusion {
    acc: Option<(PathBuf, MassMap)>,
}

impl Fusion {
    /// An empty fusion: the first map added becomes the accumulator.
    pub fn new() -> Fusion {
        Fusion::default()
    }

    /// Adds a map to the fusion.
    ///
    /// # Errors
    /// [`ShapeMismatch`] when `map`'s width or height differs from the first map added; the fusion is left as it was.
    pub fn add(&mut self, name: impl Into<PathBuf>, map: MassMap) -> Result<(), ShapeMismatch> {
        match &mut self.acc {
            None => self.acc = Some((name.into(), map)),
            Some((first, acc)) => {
                if (acc.width(), acc.height()) != (map.width(), map.height()) {
                    return Err(ShapeMismatch {
                        first: first.clone(),
                        first_size: (acc.width(), acc.height()),
                        other: name.into(),
                        other_size: (map.width(), map.height()),
                    });
                }
                combine_into(acc, &map);
            }
        }
        Ok(())
    }

    /// The fused map; `None` when no map was added.
    pub fn finish(self) -> Option<MassMap> {
        self.acc.map(|(_, m)| m)
    }
}

/// Fuses named maps; `None` for an empty list.
///
/// # Errors
/// [`ShapeMismatch`] naming the first map whose width or height differs from the first map's.
pub fn fuse<N: Into<PathBuf>>(maps: impl IntoIterator<Item = (N, MassMap)>) -> Result<Option<MassMap>, ShapeMismatch> {
    let mut fusion = Fusion::new();
    for (name, map) in maps {
        fusion.add(name, map)?;
    }
    Ok(fusion.finish())
}
