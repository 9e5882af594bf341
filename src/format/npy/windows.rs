//! A `.npy` map read a window at a time, for maps larger than memory: the
//! header is read and the length checked once, then each window's rows are
//! read where they lie in the file and validated as a whole read validates them.
//!
//! Positioned reads (`pread`), not a memory map: `Mmap::map` needs `unsafe`,
//! which the crate forbids (and `forbid` cannot be allowed for one function),
//! and a mapped file that another process truncates kills the reader with
//! SIGBUS where a read returns an error we can report. A window costs one read
//! per row; the page cache keeps what is read twice (the overlaps of tiles).

use super::cells::FileCell;
use super::header::{read_header, Header};
use crate::format::error::{FormatError, NpyProblem};
use crate::map::evidence::Evidence;
use crate::map::{categorize, CategoricalMap, Cell, Grid, MapSource, MassMap, Rect, Window};
use std::fs::File;
use std::io::BufReader;
use std::os::unix::fs::FileExt;
use std::path::{Path, PathBuf};

/// A `.npy` map file (masses or state codes, SEMANTICS §2.6) open for reading windows.
#[derive(Debug)]
pub struct NpyWindows {
    path: PathBuf,
    file: File,
    header: Header,
}

impl NpyWindows {
    /// Opens `path`, reads its header and checks the file's length against it; no cell is read yet.
    ///
    /// # Errors
    /// Those of [`super::read_any`] before the cells: a missing file, a bad header, a truncated file or trailing bytes.
    pub fn open(path: &Path) -> Result<NpyWindows, FormatError> {
        let file = crate::format::open(path)?;
        let file_len = file.metadata().map_err(|e| FormatError::read(path, e))?.len();
        let header = read_header(&mut BufReader::new(&file), path)?;
        header.check_length(file_len, path)?;
        Ok(NpyWindows { path: path.to_path_buf(), file, header })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Its header: element type and size.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// Whether it holds state codes (a categorical map) rather than masses.
    pub fn is_codes(&self) -> bool {
        self.header.is_codes()
    }

    /// The masses of the cells of `r`, validated (state codes give one-hot masses);
    /// equal to the crop of [`super::read`] of the whole file.
    ///
    /// # Errors
    /// [`FormatError::WindowOutside`] when `r` does not lie inside the map; [`FormatError::BadMass`] or
    /// [`FormatError::BadStateCode`] naming the first bad cell of the window in file order; [`FormatError::Read`], or
    /// [`NpyProblem::Truncated`] for a file that shrank since it was opened.
    pub fn masses(&self, r: Rect) -> Result<MassMap, FormatError> {
        self.read(r)
    }

    /// The states of the cells of `r` (masses categorized, Eq. 8), validated as by [`NpyWindows::masses`].
    ///
    /// # Errors
    /// Those of [`NpyWindows::masses`].
    pub fn states(&self, r: Rect) -> Result<CategoricalMap, FormatError> {
        self.read(r)
    }

    /// The cells of `r`, read row by row from the top (file order), so that the first bad cell is a whole read's.
    fn read<T: FileCell>(&self, r: Rect) -> Result<Grid<T>, FormatError> {
        let (w, h) = (self.header.width, self.header.height);
        if u64::from(r.x0) + u64::from(r.w) > u64::from(w) || u64::from(r.y0) + u64::from(r.h) > u64::from(h) {
            return Err(FormatError::WindowOutside { path: self.path.clone(), rect: r, width: w, height: h });
        }
        let cell_bytes = self.header.cell_bytes();
        let row_len = r.w as usize;
        let mut cells = vec![T::blank(); r.len()];
        let mut buf = vec![0u8; row_len * cell_bytes];
        for y in (r.y0..r.y0 + r.h).rev() {
            let file_row = u64::from(h - 1 - y);
            let first = file_row * u64::from(w) + u64::from(r.x0);
            let offset = self.header.data_offset + first * cell_bytes as u64;
            self.file.read_exact_at(&mut buf, offset).map_err(|e| self.read_error(e))?;
            let local = (y - r.y0) as usize * row_len;
            T::decode_row(self.header.dtype, &buf, &mut cells[local..local + row_len])
                .map_err(|(x, bad)| bad.at(&self.path, Cell::new(r.x0 + x as u32, y)))?;
        }
        Grid::from_cells(r.w, r.h, cells).ok_or(FormatError::EmptyMap { path: self.path.clone() })
    }

    fn read_error(&self, e: std::io::Error) -> FormatError {
        if e.kind() != std::io::ErrorKind::UnexpectedEof {
            return FormatError::read(&self.path, e);
        }
        // The file shrank after it was opened.
        let len = self.file.metadata().map_or(0, |m| m.len());
        let found = len.saturating_sub(self.header.data_offset);
        FormatError::npy(&self.path, NpyProblem::Truncated { expected: self.header.data_bytes(), found })
    }
}

impl MapSource for NpyWindows {
    fn width(&self) -> u32 {
        self.header.width
    }

    fn height(&self) -> u32 {
        self.header.height
    }

    /// State codes give their states without evidence, masses their categorization and quantised
    /// masses: the window of what [`crate::format::read_fused`] gives for the whole file.
    fn window(&self, r: Rect) -> Result<Window, FormatError> {
        if self.is_codes() {
            return Ok(Window { map: self.states(r)?, evidence: None });
        }
        let masses = self.masses(r)?;
        Ok(Window { map: categorize(&masses), evidence: Some(Evidence::of_masses(&masses)) })
    }
}
