//! Maps as NumPy `.npy` files (SEMANTICS §2.6): a float array of shape (h, w, 4)
//! in C order, channels m(∅), m(e), m(o), m(Θ), or a uint8 array of shape
//! (h, w) of state codes 0 ∅, 1 e, 2 o, 3 Θ (the masks of [`State::mask`](crate::map::State::mask));
//! rows top-down either way.
//!
//! The header is parsed here by hand ([`header`]). npyz 0.9 was weighed and
//! not taken: it allocates the header length a file claims before reading it
//! (4 GiB for a corrupt length field, as `tests/bad/huge_header_len.npy` has),
//! reads version 1 and 2 headers as UTF-8 rather than latin-1, reports every
//! header fault as one I/O error, and brings num-bigint and a second
//! Python-literal parser. The data are streamed in batches of rows through one
//! buffer of a few MiB straight into the grid, so a 10,000 × 10,000 map
//! (3.2 GB of f64) never exists twice in memory. Every cell is validated.
//!
//! Maps larger than memory are read and written a window at a time:
//! [`NpyWindows`] reads, [`NpyCodesWriter`] and [`NpyMassesWriter`] write.

mod cells;
pub mod header;
mod window_writer;
mod windows;

pub use cells::accept_masses;
pub use header::{read_header, Dtype, Header};
pub use window_writer::{NpyCodesWriter, NpyMassesWriter};
pub use windows::NpyWindows;

use super::error::{FormatError, NpyProblem};
use super::AnyMap;
use crate::format::output::{bytes_writer, is_stream, write_atomically, write_together, Writer};
use crate::map::{CategoricalMap, Cell, Grid, MapFrame, MassMap};
use cells::FileCell;
use rayon::prelude::*;
use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::Path;

/// Rows are read and written in batches of about this many bytes.
const BATCH_BYTES: usize = 8 << 20;

/// Reads a `.npy` map as it is stored: state codes give a categorical map, floats a mass map.
///
/// # Errors
/// Those of [`read_any_with_progress`].
pub fn read_any(path: &Path) -> Result<AnyMap, FormatError> {
    read_any_with_progress(path, &mut |_, _| {})
}

/// [`read_any`], calling `progress(rows_done, rows_total)` after each batch of rows.
///
/// # Errors
/// [`FormatError::NotFound`], [`FormatError::IsDirectory`], [`FormatError::Read`] and those of [`read_header`];
/// [`NpyProblem::Truncated`]/[`NpyProblem::TrailingBytes`] when the data do not match the header's shape;
/// [`FormatError::BadMass`] naming the first cell (file order) with masses NaN, negative or not summing to 1,
/// [`FormatError::BadStateCode`] the first with a state code above 3.
pub fn read_any_with_progress(path: &Path, progress: &mut dyn FnMut(u64, u64)) -> Result<AnyMap, FormatError> {
    let (header, reader) = open_checked(path)?;
    if header.is_codes() {
        read_grid(path, &header, reader, progress).map(AnyMap::Categorical)
    } else {
        read_grid(path, &header, reader, progress).map(AnyMap::Mass)
    }
}

/// Reads a mass map (state codes become one-hot masses), validating every cell:
/// [`read_with_progress`] without progress.
///
/// # Errors
/// Those of [`read_with_progress`].
pub fn read(path: &Path) -> Result<MassMap, FormatError> {
    read_with_progress(path, &mut |_, _| {})
}

/// Reads a mass map, calling `progress(rows_done, rows_total)` after each batch of rows.
///
/// # Errors
/// Those of [`read_any_with_progress`].
pub fn read_with_progress(path: &Path, progress: &mut dyn FnMut(u64, u64)) -> Result<MassMap, FormatError> {
    let (header, reader) = open_checked(path)?;
    read_grid(path, &header, reader, progress)
}

/// Reads a categorical map: state codes as they are, masses categorized cell by
/// cell (Eq. 8) as they are read, so that a mass file never takes 32 bytes a cell.
///
/// # Errors
/// Those of [`read_any_with_progress`].
pub fn read_categorical_with_progress(
    path: &Path,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<CategoricalMap, FormatError> {
    let (header, reader) = open_checked(path)?;
    read_grid(path, &header, reader, progress)
}

/// The file opened, its header read and its length checked against the header.
fn open_checked(path: &Path) -> Result<(Header, BufReader<File>), FormatError> {
    let file = super::open(path)?;
    let file_len = file.metadata().map_err(|e| FormatError::read(path, e))?.len();
    let mut reader = BufReader::new(file);
    let header = read_header(&mut reader, path)?;
    header.check_length(file_len, path)?;
    Ok((header, reader))
}

/// The data after the header, decoded into a grid of `T` in batches of rows.
fn read_grid<T: FileCell>(
    path: &Path,
    header: &Header,
    mut reader: impl Read,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Grid<T>, FormatError> {
    let (w, h) = (header.width as usize, header.height as usize);
    let row_bytes = w * header.cell_bytes();
    let rows_per_batch = (BATCH_BYTES / row_bytes).max(1);
    // Any value: every cell is overwritten. Filled in parallel, so the page faults of a large map are shared out too.
    let blank = T::blank();
    let mut cells: Vec<T> = (0..w * h).into_par_iter().map(|_| blank.clone()).collect();
    // One buffer, read then decoded in parallel. (Reading the next batch while
    // decoding this one was measured slower on two cores: the reader takes a core.)
    let mut buf = vec![0u8; rows_per_batch.min(h) * row_bytes];
    let mut file_row = 0usize;
    while file_row < h {
        let n = rows_per_batch.min(h - file_row);
        let bytes = &mut buf[..n * row_bytes];
        reader.read_exact(bytes).map_err(|e| {
            if e.kind() == std::io::ErrorKind::UnexpectedEof {
                // The file shrank while we read it.
                let (expected, found) = (header.data_bytes(), (file_row * row_bytes) as u64);
                FormatError::npy(path, NpyProblem::Truncated { expected, found })
            } else {
                FormatError::read(path, e)
            }
        })?;
        // File rows file_row..file_row+n are grid rows h-file_row-n..h-file_row, reversed.
        let y_low = h - file_row - n;
        let target = &mut cells[y_low * w..(h - file_row) * w];
        let results: Vec<Result<(), _>> = target
            .par_chunks_mut(w)
            .rev()
            .zip(bytes.par_chunks(row_bytes))
            .map(|(row, data)| T::decode_row(header.dtype, data, row))
            .collect();
        // The first bad cell in file order, so the message does not depend on scheduling.
        if let Some((i, (x, bad))) = results.into_iter().enumerate().find_map(|(i, r)| r.err().map(|e| (i, e))) {
            let y = (h - 1 - (file_row + i)) as u32;
            return Err(bad.at(path, Cell::new(x as u32, y)));
        }
        file_row += n;
        progress(file_row as u64, h as u64);
    }
    Grid::from_cells(header.width, header.height, cells).ok_or(FormatError::EmptyMap { path: path.to_path_buf() })
}

/// Writes a mass map as little-endian float64, top row first, atomically;
/// with a frame, its sidecar (see [`super::frame`]) is written together with it.
///
/// # Errors
/// [`FormatError::Write`] naming the `.npy` or its sidecar, whichever cannot be written.
pub fn write(path: &Path, map: &MassMap, frame: Option<&MapFrame>) -> Result<(), FormatError> {
    let (w, h) = (map.width(), map.height());
    write_with_frame(path, frame, w, h, &|out| {
        out.write_all(&header::masses_header(w, h))?;
        write_rows(out, map, 32, |bytes, m| {
            for (c, v) in bytes.chunks_exact_mut(8).zip(m.0) {
                c.copy_from_slice(&v.to_le_bytes());
            }
        })
    })
}

/// Writes a categorical map as uint8 state codes (`|u1`, shape (h, w)), top row
/// first, atomically: 1 byte a cell against the 32 of [`write()`]'s masses. With a
/// frame, its sidecar is written together with it.
///
/// # Errors
/// [`FormatError::Write`] naming the `.npy` or its sidecar, whichever cannot be written.
pub fn write_codes(path: &Path, map: &CategoricalMap, frame: Option<&MapFrame>) -> Result<(), FormatError> {
    let (w, h) = (map.width(), map.height());
    write_with_frame(path, frame, w, h, &|out| {
        out.write_all(&header::codes_header(w, h))?;
        write_rows(out, map, 1, |byte, s| byte[0] = s.mask())
    })
}

/// The array written by `array`, alone or together with the frame's sidecar.
fn write_with_frame(
    path: &Path,
    frame: Option<&MapFrame>,
    width: u32,
    height: u32,
    array: &dyn Fn(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), FormatError> {
    // Standard output has no place for the frame's sidecar; a file written without a frame loses
    // the one an earlier map left (`is_stream` is also true of `-`).
    let Some(frame) = frame.filter(|_| path.as_os_str() != "-") else {
        let stream = is_stream(path);
        write_atomically(path, array).map_err(|e| FormatError::write(path, e))?;
        return if stream { Ok(()) } else { super::frame::remove_stale_sidecar(path) };
    };
    let sidecar = super::frame::sidecar_for(path);
    let bytes = super::frame::sidecar_bytes(frame, width, height);
    let files: Vec<(&Path, Writer<'_>)> = vec![(path, Box::new(array)), (&sidecar, bytes_writer(&bytes))];
    write_together(files).map_err(|(p, e)| FormatError::write(&p, e))
}

/// The rows of `map` top-down, `cell_bytes` a cell filled by `encode`, converted in parallel batches.
fn write_rows<T: Sync>(
    out: &mut impl Write,
    map: &Grid<T>,
    cell_bytes: usize,
    encode: impl Fn(&mut [u8], &T) + Sync,
) -> std::io::Result<()> {
    let (w, h) = (map.width() as usize, map.height() as usize);
    let row_bytes = w * cell_bytes;
    let rows_per_batch = (BATCH_BYTES / row_bytes.max(1)).max(1);
    let mut buf = vec![0u8; rows_per_batch.min(h) * row_bytes];
    let mut file_row = 0;
    while file_row < h {
        let n = rows_per_batch.min(h - file_row);
        let y_low = h - file_row - n;
        let source = &map.cells()[y_low * w..(h - file_row) * w];
        buf[..n * row_bytes].par_chunks_mut(row_bytes).zip(source.par_chunks(w).rev()).for_each(|(bytes, row)| {
            for (b, cell) in bytes.chunks_exact_mut(cell_bytes).zip(row) {
                encode(b, cell);
            }
        });
        out.write_all(&buf[..n * row_bytes])?;
        file_row += n;
    }
    Ok(())
}
