//! The derived map written a window at a time to a `.npy` of state codes, for
//! outputs that need not fit in memory: the command line's `solve --tile N -o
//! X.npy`, and the Python package's tile assembly (which takes tile results
//! computed on other machines).

use super::{DerivedSink, TileError};
use crate::format::npy::NpyCodesWriter;
use crate::format::FormatError;
use crate::map::{CategoricalMap, Cell, MapFrame, Rect, State};
use std::path::Path;

/// A [`DerivedSink`] over an [`NpyCodesWriter`]: nothing appears under the output's
/// name until [`NpySink::finish`].
pub struct NpySink(NpyCodesWriter);

impl NpySink {
    /// The temporary file of a `width` × `height` map beside `path`.
    ///
    /// # Errors
    /// Those of [`NpyCodesWriter::create`].
    pub fn create(path: &Path, width: u32, height: u32) -> Result<NpySink, FormatError> {
        NpyCodesWriter::create(path, width, height).map(NpySink)
    }

    /// Renames the written map over the output, with the frame's sidecar if given.
    ///
    /// # Errors
    /// Those of [`NpyCodesWriter::finish`]: a cell no core covered, a file that cannot be written.
    pub fn finish(self, frame: Option<&MapFrame>) -> Result<(), FormatError> {
        self.0.finish(frame)
    }
}

impl DerivedSink for NpySink {
    fn put(&mut self, core: Rect, derived: &CategoricalMap) -> Result<(), TileError> {
        Ok(self.0.put(core, derived)?)
    }

    fn states_at(&mut self, cells: &[Cell]) -> Result<Vec<State>, TileError> {
        Ok(self.0.states_at(cells)?)
    }

    fn put_cells(&mut self, cells: &[(Cell, State)]) -> Result<(), TileError> {
        Ok(self.0.put_cells(cells)?)
    }
}
