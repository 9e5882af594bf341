//! `.npy` maps written a window at a time, for maps larger than memory: the
//! file is created full size as the temporary sibling of the output, each
//! window's rows are written where they lie (positioned writes, so several
//! threads may write at once), and `finish` renames it over the output once
//! the windows cover the map. Dropped before that, the temporary file is
//! removed: nothing half-written appears under the output's name.

use super::header::{codes_header, masses_header};
use crate::format::output::{bytes_writer, is_stream, InPlaceOutput, Writer};
use crate::format::FormatError;
use crate::map::{CategoricalMap, Cell, Grid, MapFrame, Mass, MassMap, Rect, State};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A map of uint8 state codes (`|u1`, shape (h, w)) written a window at a time.
pub struct NpyCodesWriter(WindowedNpy);

impl NpyCodesWriter {
    /// Creates the temporary file of a `width` × `height` map beside `path`.
    ///
    /// # Errors
    /// [`FormatError::NeedsRegularFile`] for `-`, a device or a FIFO; [`FormatError::EmptyMap`] for a zero side;
    /// [`FormatError::Write`] when the file cannot be created (a missing folder, a full disk).
    pub fn create(path: &Path, width: u32, height: u32) -> Result<NpyCodesWriter, FormatError> {
        WindowedNpy::create(path, width, height, codes_header(width, height), 1).map(NpyCodesWriter)
    }

    /// Writes `part`, the cells of `r` (its cell (0, 0) is `r`'s (x0, y0)).
    ///
    /// # Errors
    /// [`FormatError::WindowOutside`], [`FormatError::WindowSize`] when `part` is not `r`'s size,
    /// [`FormatError::Write`].
    pub fn put(&self, r: Rect, part: &CategoricalMap) -> Result<(), FormatError> {
        self.0.put(r, part, encode_state)
    }

    /// Writes single cells over what was put before (later entries win over earlier ones).
    ///
    /// # Errors
    /// [`FormatError::WindowOutside`] for a cell off the map, [`FormatError::Write`].
    pub fn put_cells(&self, cells: &[(Cell, State)]) -> Result<(), FormatError> {
        self.0.put_cells(cells, encode_state)
    }

    /// The states written so far at `cells` (a cell never written reads as ∅, code 0).
    ///
    /// # Errors
    /// [`FormatError::WindowOutside`] for a cell off the map, [`FormatError::Write`] when the file cannot be read.
    pub fn states_at(&self, cells: &[Cell]) -> Result<Vec<State>, FormatError> {
        let w = &self.0;
        cells
            .iter()
            .map(|c| {
                if c.x >= w.width || c.y >= w.height {
                    return Err(w.outside(Rect { x0: c.x, y0: c.y, w: 1, h: 1 }));
                }
                let mut b = [0u8];
                w.out.read_at(&mut b, w.offset(c.x, c.y)).map_err(|e| FormatError::write(&w.path, e))?;
                Ok(State::from_mask(b[0] & 3))
            })
            .collect()
    }

    /// Syncs the file and renames it over the output, with the frame's sidecar if given.
    ///
    /// # Errors
    /// [`FormatError::NotCovered`] naming a cell no [`put`](Self::put) wrote (the file is removed);
    /// [`FormatError::Write`] naming the file that could not be written or renamed.
    pub fn finish(self, frame: Option<&MapFrame>) -> Result<(), FormatError> {
        self.0.finish(frame)
    }
}

/// A mass map (`<f8`, shape (h, w, 4)) written a window at a time.
pub struct NpyMassesWriter(WindowedNpy);

impl NpyMassesWriter {
    /// Creates the temporary file of a `width` × `height` map beside `path`.
    ///
    /// # Errors
    /// Those of [`NpyCodesWriter::create`], and [`FormatError::TooLarge`] for a file beyond 2⁶⁴ bytes.
    pub fn create(path: &Path, width: u32, height: u32) -> Result<NpyMassesWriter, FormatError> {
        WindowedNpy::create(path, width, height, masses_header(width, height), 32).map(NpyMassesWriter)
    }

    /// Writes `part`, the masses of the cells of `r` (not validated, as [`super::write`] does not).
    ///
    /// # Errors
    /// Those of [`NpyCodesWriter::put`].
    pub fn put(&self, r: Rect, part: &MassMap) -> Result<(), FormatError> {
        self.0.put(r, part, encode_mass)
    }

    /// Writes single cells over what was put before (later entries win over earlier ones).
    ///
    /// # Errors
    /// Those of [`NpyCodesWriter::put_cells`].
    pub fn put_cells(&self, cells: &[(Cell, Mass)]) -> Result<(), FormatError> {
        self.0.put_cells(cells, encode_mass)
    }

    /// Syncs the file and renames it over the output, with the frame's sidecar if given.
    ///
    /// # Errors
    /// Those of [`NpyCodesWriter::finish`].
    pub fn finish(self, frame: Option<&MapFrame>) -> Result<(), FormatError> {
        self.0.finish(frame)
    }
}

fn encode_state(bytes: &mut [u8], s: &State) {
    bytes[0] = s.mask();
}

fn encode_mass(bytes: &mut [u8], m: &Mass) {
    for (b, v) in bytes.chunks_exact_mut(8).zip(m.0) {
        b.copy_from_slice(&v.to_le_bytes());
    }
}

/// What both writers share: the file, its layout and the windows put so far.
struct WindowedNpy {
    out: InPlaceOutput,
    path: PathBuf,
    width: u32,
    height: u32,
    data_offset: u64,
    cell_bytes: usize,
    /// Every rectangle `put`, for the check that they cover the map.
    covered: Mutex<Vec<Rect>>,
}

impl WindowedNpy {
    fn create(path: &Path, width: u32, height: u32, header: Vec<u8>, cell_bytes: usize) -> Result<Self, FormatError> {
        if is_stream(path) {
            return Err(FormatError::NeedsRegularFile { path: path.to_path_buf() });
        }
        if width == 0 || height == 0 {
            return Err(FormatError::EmptyMap { path: path.to_path_buf() });
        }
        let data_offset = header.len() as u64;
        let len = (u64::from(width) * u64::from(height))
            .checked_mul(cell_bytes as u64)
            .and_then(|n| n.checked_add(data_offset))
            .ok_or(FormatError::TooLarge { path: path.to_path_buf(), width: width.into(), height: height.into() })?;
        let out = InPlaceOutput::create(path, len).map_err(|e| FormatError::write(path, e))?;
        out.write_at(&header, 0).map_err(|e| FormatError::write(path, e))?;
        Ok(WindowedNpy {
            out,
            path: path.to_path_buf(),
            width,
            height,
            data_offset,
            cell_bytes,
            covered: Mutex::new(Vec::new()),
        })
    }

    /// Where cell (x, y) starts in the file: rows top-down.
    fn offset(&self, x: u32, y: u32) -> u64 {
        let index = u64::from(self.height - 1 - y) * u64::from(self.width) + u64::from(x);
        self.data_offset + index * self.cell_bytes as u64
    }

    fn outside(&self, rect: Rect) -> FormatError {
        FormatError::WindowOutside { path: self.path.clone(), rect, width: self.width, height: self.height }
    }

    fn put<T>(&self, r: Rect, part: &Grid<T>, encode: fn(&mut [u8], &T)) -> Result<(), FormatError> {
        if u64::from(r.x0) + u64::from(r.w) > u64::from(self.width)
            || u64::from(r.y0) + u64::from(r.h) > u64::from(self.height)
        {
            return Err(self.outside(r));
        }
        if (part.width(), part.height()) != (r.w, r.h) {
            let (width, height) = (part.width(), part.height());
            return Err(FormatError::WindowSize { path: self.path.clone(), rect: r, width, height });
        }
        let mut buf = vec![0u8; r.w as usize * self.cell_bytes];
        for local_y in 0..r.h {
            for (b, cell) in buf.chunks_exact_mut(self.cell_bytes).zip(part.row(local_y)) {
                encode(b, cell);
            }
            self.out
                .write_at(&buf, self.offset(r.x0, r.y0 + local_y))
                .map_err(|e| FormatError::write(&self.path, e))?;
        }
        if !r.is_empty() {
            self.covered.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).push(r);
        }
        Ok(())
    }

    fn put_cells<T>(&self, cells: &[(Cell, T)], encode: fn(&mut [u8], &T)) -> Result<(), FormatError> {
        if let Some((c, _)) = cells.iter().find(|(c, _)| c.x >= self.width || c.y >= self.height) {
            return Err(self.outside(Rect { x0: c.x, y0: c.y, w: 1, h: 1 }));
        }
        // In file order, so that neighbouring cells go out in one write; a stable sort
        // keeps a cell's later entry after its earlier one.
        let mut order: Vec<(u64, &T)> = cells.iter().map(|(c, v)| (self.offset(c.x, c.y), v)).collect();
        order.sort_by_key(|(offset, _)| *offset);
        let step = self.cell_bytes as u64;
        let mut run: Vec<u8> = Vec::new();
        let mut run_start = 0u64;
        for (i, (offset, value)) in order.iter().enumerate() {
            if order.get(i + 1).is_some_and(|(next, _)| next == offset) {
                continue; // a later entry for the same cell follows
            }
            if !run.is_empty() && run_start + run.len() as u64 != *offset {
                self.out.write_at(&run, run_start).map_err(|e| FormatError::write(&self.path, e))?;
                run.clear();
            }
            if run.is_empty() {
                run_start = *offset;
            }
            let at = run.len();
            run.resize(at + step as usize, 0);
            encode(&mut run[at..], value);
        }
        if !run.is_empty() {
            self.out.write_at(&run, run_start).map_err(|e| FormatError::write(&self.path, e))?;
        }
        Ok(())
    }

    fn finish(self, frame: Option<&MapFrame>) -> Result<(), FormatError> {
        let covered = self.covered.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(cell) = first_uncovered(&covered, self.width, self.height) {
            return Err(FormatError::NotCovered { path: self.path.clone(), cell });
        }
        drop(covered);
        let sidecar = crate::format::frame::sidecar_for(&self.path);
        let bytes = frame.map(|f| crate::format::frame::sidecar_bytes(f, self.width, self.height));
        let companions: Vec<(&Path, Writer<'_>)> = bytes.iter().map(|b| (sidecar.as_path(), bytes_writer(b))).collect();
        let path = self.path.clone();
        self.out
            .commit(companions)
            .map_err(|(p, e)| FormatError::write(if p == sidecar { &sidecar } else { &path }, e))?;
        if frame.is_none() {
            crate::format::frame::remove_stale_sidecar(&path)?;
        }
        Ok(())
    }
}

/// The first cell (bottom row first, then left to right) that none of `rects` holds, if any.
fn first_uncovered(rects: &[Rect], width: u32, height: u32) -> Option<Cell> {
    // Bands of rows between the rectangles' top and bottom edges: within a band every
    // row meets the same rectangles, so one row stands for the band.
    let mut edges: Vec<u32> = rects.iter().flat_map(|r| [r.y0, r.y0 + r.h]).chain([0, height]).collect();
    edges.sort_unstable();
    edges.dedup();
    for band in edges.windows(2).filter(|b| b[0] < height) {
        let y = band[0];
        let mut spans: Vec<(u32, u32)> =
            rects.iter().filter(|r| r.y0 <= y && y < r.y0 + r.h).map(|r| (r.x0, r.x0 + r.w)).collect();
        spans.sort_unstable();
        let mut reached = 0;
        for (x0, x1) in spans {
            if x0 > reached {
                break;
            }
            reached = reached.max(x1);
        }
        if reached < width {
            return Some(Cell::new(reached, y));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_cell_no_rectangle_holds() {
        let r = |x0, y0, w, h| Rect { x0, y0, w, h };
        assert_eq!(first_uncovered(&[r(0, 0, 4, 3)], 4, 3), None);
        assert_eq!(first_uncovered(&[r(0, 0, 2, 3), r(2, 0, 2, 3)], 4, 3), None);
        assert_eq!(first_uncovered(&[r(0, 0, 2, 3), r(3, 0, 1, 3)], 4, 3), Some(Cell::new(2, 0)));
        assert_eq!(first_uncovered(&[r(0, 0, 4, 1), r(0, 2, 4, 1)], 4, 3), Some(Cell::new(0, 1)));
        // Overlapping windows, as tiles' grown windows overlap.
        assert_eq!(first_uncovered(&[r(0, 0, 3, 3), r(1, 1, 3, 2), r(2, 0, 2, 1)], 4, 3), None);
        assert_eq!(first_uncovered(&[], 4, 3), Some(Cell::new(0, 0)));
    }

    /// Offsets past 4 GiB (a 20,000² mass map is 12.8 GB), in a sparse file that takes no disk.
    #[test]
    fn offsets_of_large_maps_are_exact() {
        let dir = tempfile::tempdir().expect("tempdir");
        let (w, h) = (20_000, 20_000);
        let writer = NpyMassesWriter::create(&dir.path().join("m.npy"), w, h).expect("create");
        let offset = |x, y| writer.0.offset(x, y);
        assert_eq!(offset(0, h - 1), 128, "the top row comes first");
        assert_eq!(offset(w - 1, 0), 128 + (u64::from(w) * u64::from(h) - 1) * 32);
        assert_eq!(offset(5, h - 2), 128 + (u64::from(w) + 5) * 32);
        writer.put_cells(&[(Cell::new(w - 1, 0), Mass::VACUOUS)]).expect("the last cell");
    }
}
