//! Mass maps as NumPy `.npy` files: a float array of shape (h, w, 4) in C
//! order, channels m(∅), m(e), m(o), m(Θ), rows top-down.
//!
//! The header is parsed here by hand: it is a magic string, a version, a
//! length and one small Python dict literal (`{'descr': '<f8',
//! 'fortran_order': False, 'shape': (h, w, 4), }`). npyz 0.9 was weighed and
//! not taken: it allocates the header length a file claims before reading it
//! (4 GiB for a corrupt length field, as `tests/bad/huge_header_len.npy` has),
//! reads version 1 and 2 headers as UTF-8 rather than latin-1, reports every
//! header fault as one I/O error, and brings num-bigint and a second
//! Python-literal parser. The data are streamed in batches of rows through one
//! buffer of a few MiB straight into the grid, so a 10,000 × 10,000 map
//! (3.2 GB of f64) never exists twice in memory. Every cell is validated.

use super::error::{FormatError, NpyProblem};
use crate::format::output::{bytes_writer, write_atomically, write_together, Writer};
use crate::map::{Cell, Grid, MapFrame, Mass, MassError, MassMap};
use rayon::prelude::*;
use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::Path;

const MAGIC: &[u8; 6] = b"\x93NUMPY";
/// Rows are read and written in batches of about this many bytes.
const BATCH_BYTES: usize = 8 << 20;

/// The element types read: float64 and float32, either byte order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dtype {
    /// `<f8`: little-endian float64 (also `=f8` on a little-endian machine).
    F64Le,
    /// `>f8`: big-endian float64 (also `=f8` on a big-endian machine).
    F64Be,
    /// `<f4`: little-endian float32 (also `=f4` on a little-endian machine).
    F32Le,
    /// `>f4`: big-endian float32 (also `=f4` on a big-endian machine).
    F32Be,
}

impl Dtype {
    fn parse(descr: &str) -> Option<Dtype> {
        // `=` is native order and `|` "not applicable"; numpy writes `<` or `>` for floats.
        let native_le = cfg!(target_endian = "little");
        match descr {
            "<f8" => Some(Dtype::F64Le),
            ">f8" => Some(Dtype::F64Be),
            "<f4" => Some(Dtype::F32Le),
            ">f4" => Some(Dtype::F32Be),
            "=f8" => Some(if native_le { Dtype::F64Le } else { Dtype::F64Be }),
            "=f4" => Some(if native_le { Dtype::F32Le } else { Dtype::F32Be }),
            _ => None,
        }
    }

    fn size(self) -> usize {
        match self {
            Dtype::F64Le | Dtype::F64Be => 8,
            Dtype::F32Le | Dtype::F32Be => 4,
        }
    }
}

/// The facts of a `.npy` header.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// The element type, from `descr`.
    pub dtype: Dtype,
    /// Rows: h of the shape (h, w, 4).
    pub height: u32,
    /// Columns: w of the shape (h, w, 4).
    pub width: u32,
    /// Bytes before the data.
    pub data_offset: u64,
}

impl Header {
    fn data_bytes(&self) -> u64 {
        self.height as u64 * self.width as u64 * 4 * self.dtype.size() as u64
    }
}

/// Reads a mass map from a `.npy` file (SEMANTICS §2.6), validating every cell:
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
/// [`FormatError::NotFound`], [`FormatError::IsDirectory`], [`FormatError::Read`] and those of [`read_header`];
/// [`NpyProblem::Truncated`]/[`NpyProblem::TrailingBytes`] when the data do not match the header's shape;
/// [`FormatError::BadMass`] naming the first cell (file order) with masses NaN, negative or not summing to 1.
pub fn read_with_progress(path: &Path, progress: &mut dyn FnMut(u64, u64)) -> Result<MassMap, FormatError> {
    let file = super::open(path)?;
    let file_len = file.metadata().map_err(|e| FormatError::read(path, e))?.len();
    let mut reader = BufReader::new(file);
    let header = read_header(&mut reader, path)?;
    let expected = header.data_bytes();
    let found = file_len.saturating_sub(header.data_offset);
    if found < expected {
        return Err(FormatError::npy(path, NpyProblem::Truncated { expected, found }));
    }
    if found > expected {
        return Err(FormatError::npy(path, NpyProblem::TrailingBytes { extra: found - expected }));
    }
    let (w, h) = (header.width as usize, header.height as usize);
    let row_bytes = w * 4 * header.dtype.size();
    let rows_per_batch = (BATCH_BYTES / row_bytes).max(1);
    // Filled in parallel, so the page faults of a large map are shared out too.
    let mut cells: Vec<Mass> = (0..w * h).into_par_iter().map(|_| Mass::default()).collect();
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
                FormatError::npy(path, NpyProblem::Truncated { expected, found: (file_row * row_bytes) as u64 })
            } else {
                FormatError::read(path, e)
            }
        })?;
        // File rows file_row..file_row+n are grid rows h-file_row-n..h-file_row, reversed.
        let y_low = h - file_row - n;
        let target = &mut cells[y_low * w..(h - file_row) * w];
        let results: Vec<Result<(), (usize, MassError)>> = target
            .par_chunks_mut(w)
            .rev()
            .zip(bytes.par_chunks(row_bytes))
            .map(|(row, data)| decode_row(header.dtype, data, row))
            .collect();
        // The first bad cell in file order, so the message does not depend on scheduling.
        if let Some((i, (x, source))) = results.into_iter().enumerate().find_map(|(i, r)| r.err().map(|e| (i, e))) {
            let y = (h - 1 - (file_row + i)) as u32;
            return Err(FormatError::BadMass {
                path: path.to_path_buf(),
                cell: Cell::new(x as u32, y),
                problem: source,
            });
        }
        file_row += n;
        progress(file_row as u64, h as u64);
    }
    Grid::from_cells(header.width, header.height, cells).ok_or(FormatError::EmptyMap { path: path.to_path_buf() })
}

/// Decodes one row and validates it; the column of the first invalid cell on error.
fn decode_row(dtype: Dtype, data: &[u8], row: &mut [Mass]) -> Result<(), (usize, MassError)> {
    // One loop per element type, so the conversion is inlined into it.
    match dtype {
        Dtype::F64Le => decode_with::<8>(data, row, f64::from_le_bytes, false),
        Dtype::F64Be => decode_with::<8>(data, row, f64::from_be_bytes, false),
        Dtype::F32Le => decode_with::<4>(data, row, |b| f32::from_le_bytes(b) as f64, true),
        Dtype::F32Be => decode_with::<4>(data, row, |b| f32::from_be_bytes(b) as f64, true),
    }
}

#[inline(always)]
fn decode_with<const N: usize>(
    data: &[u8],
    row: &mut [Mass],
    value: impl Fn([u8; N]) -> f64,
    float32: bool,
) -> Result<(), (usize, MassError)> {
    let at = |b: &[u8], i: usize| {
        let mut a = [0u8; N];
        a.copy_from_slice(&b[i * N..(i + 1) * N]);
        value(a)
    };
    for (x, (cell, b)) in row.iter_mut().zip(data.chunks_exact(4 * N)).enumerate() {
        *cell = accept_masses(Mass([at(b, 0), at(b, 1), at(b, 2), at(b, 3)]), float32).map_err(|e| (x, e))?;
    }
    Ok(())
}

/// One cell's masses as numpy holds them, accepted by SEMANTICS §2.6's rule: float32
/// values (`float32`), or float64 values that are all float32 numbers, summing to one
/// within float32 precision are rescaled to sum to one; then [`Mass::validate`].
///
/// # Errors
/// The [`MassError`] of [`Mass::validate`].
pub fn accept_masses(mut m: Mass, float32: bool) -> Result<Mass, MassError> {
    // float64 arrays often hold float32 values (`a.astype(np.float64)`): they miss 1 alike.
    if float32 || m.0.iter().all(|v| f64::from(*v as f32) == *v) {
        m = renormalised_f32(m);
    }
    m.validate()?;
    Ok(m)
}

/// How far float32 masses may be from summing to one: four values rounded to
/// 24-bit mantissas miss 1 by up to a few 1e-8, far above `SUM_TOLERANCE`.
const F32_SUM_TOLERANCE: f64 = 1e-6;

/// Masses that sum to one within float32 precision are scaled to sum to one
/// in f64; anything else is left for `Mass::validate` to reject.
fn renormalised_f32(m: Mass) -> Mass {
    let sum: f64 = m.0.iter().sum();
    if m.0.iter().all(|v| *v >= 0.0) && (sum - 1.0).abs() <= F32_SUM_TOLERANCE {
        Mass(m.0.map(|v| v / sum))
    } else {
        m
    }
}

/// Reads the magic string, version and header dict.
///
/// # Errors
/// [`FormatError::Npy`] for a bad magic string, version, truncated or malformed header, a dtype other than
/// float64/float32, Fortran order or a shape other than (h, w, 4); [`FormatError::EmptyMap`] for a zero side,
/// [`FormatError::TooLarge`] for a map that cannot be held; [`FormatError::Read`] when reading fails.
pub fn read_header(reader: &mut impl Read, path: &Path) -> Result<Header, FormatError> {
    let err = |p| FormatError::npy(path, p);
    let mut start = [0u8; 8];
    read_fully(reader, &mut start).map_err(|e| e.map_or(err(NpyProblem::BadMagic), |e| FormatError::read(path, e)))?;
    if &start[..6] != MAGIC {
        return Err(err(NpyProblem::BadMagic));
    }
    let (major, minor) = (start[6], start[7]);
    let len_size = match major {
        1 => 2,
        2 | 3 => 4,
        _ => return Err(err(NpyProblem::BadVersion(major, minor))),
    };
    let mut len_bytes = [0u8; 4];
    read_fully(reader, &mut len_bytes[..len_size])
        .map_err(|e| e.map_or(err(NpyProblem::TruncatedHeader), |e| FormatError::read(path, e)))?;
    let header_len = u32::from_le_bytes(len_bytes) as usize;
    // Read through `take`, so a length field claiming gigabytes allocates no more than the file holds.
    let mut text = Vec::new();
    reader.take(header_len as u64).read_to_end(&mut text).map_err(|e| FormatError::read(path, e))?;
    if text.len() < header_len {
        return Err(err(NpyProblem::TruncatedHeader));
    }
    // Version 1 and 2 headers are latin-1, version 3 UTF-8; ours are ASCII either way.
    let text: String = text.iter().map(|&b| b as char).collect();
    let dict = parse_header_dict(text.trim_end()).ok_or_else(|| err(NpyProblem::BadHeader(text.trim().to_string())))?;
    let dtype = Dtype::parse(&dict.descr).ok_or_else(|| err(NpyProblem::BadDtype(dict.descr)))?;
    if dict.fortran_order {
        return Err(err(NpyProblem::FortranOrder));
    }
    let [h, w, 4] = dict.shape[..] else {
        return Err(err(NpyProblem::BadShape(dict.shape)));
    };
    if w == 0 || h == 0 {
        return Err(FormatError::EmptyMap { path: path.to_path_buf() });
    }
    let too_large = || FormatError::TooLarge { path: path.to_path_buf(), width: w, height: h };
    let (width, height) = (u32::try_from(w).map_err(|_| too_large())?, u32::try_from(h).map_err(|_| too_large())?);
    // 32 bytes per cell in memory; checked, so that no product wraps around.
    w.checked_mul(h).and_then(|n| n.checked_mul(32)).and_then(|b| usize::try_from(b).ok()).ok_or_else(too_large)?;
    Ok(Header { dtype, height, width, data_offset: (6 + 2 + len_size + header_len) as u64 })
}

/// `read_exact`, with `Err(None)` for a file that ends early.
fn read_fully(reader: &mut impl Read, buf: &mut [u8]) -> Result<(), Option<std::io::Error>> {
    reader.read_exact(buf).map_err(|e| (e.kind() != std::io::ErrorKind::UnexpectedEof).then_some(e))
}

struct HeaderDict {
    descr: String,
    fortran_order: bool,
    shape: Vec<u64>,
}

/// Parses `{'descr': '<f8', 'fortran_order': False, 'shape': (3, 2, 4), }`
/// (keys in any order, trailing commas allowed).
fn parse_header_dict(text: &str) -> Option<HeaderDict> {
    let mut p = DictParser { s: text.as_bytes(), i: 0 };
    let (mut descr, mut fortran, mut shape) = (None, None, None);
    p.expect(b'{')?;
    loop {
        if p.eat(b'}') {
            break;
        }
        let key = p.string()?;
        p.expect(b':')?;
        match key.as_str() {
            "descr" => descr = Some(p.string()?),
            "fortran_order" => fortran = Some(p.boolean()?),
            "shape" => shape = Some(p.tuple()?),
            _ => return None,
        }
        if !p.eat(b',') {
            p.expect(b'}')?;
            break;
        }
    }
    p.skip_ws();
    (p.i == p.s.len()).then_some(())?;
    Some(HeaderDict { descr: descr?, fortran_order: fortran?, shape: shape? })
}

struct DictParser<'a> {
    s: &'a [u8],
    i: usize,
}

impl DictParser<'_> {
    fn skip_ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    fn eat(&mut self, c: u8) -> bool {
        self.skip_ws();
        let hit = self.s.get(self.i) == Some(&c);
        if hit {
            self.i += 1;
        }
        hit
    }

    fn expect(&mut self, c: u8) -> Option<()> {
        self.eat(c).then_some(())
    }

    fn string(&mut self) -> Option<String> {
        self.skip_ws();
        let q = *self.s.get(self.i).filter(|&&q| q == b'\'' || q == b'"')?;
        let start = self.i + 1;
        let len = self.s[start..].iter().position(|&b| b == q)?;
        self.i = start + len + 1;
        std::str::from_utf8(&self.s[start..start + len]).ok().map(str::to_string)
    }

    fn boolean(&mut self) -> Option<bool> {
        self.skip_ws();
        for (word, value) in [("True", true), ("False", false)] {
            if self.s[self.i..].starts_with(word.as_bytes()) {
                self.i += word.len();
                return Some(value);
            }
        }
        None
    }

    fn tuple(&mut self) -> Option<Vec<u64>> {
        self.expect(b'(')?;
        let mut items = Vec::new();
        loop {
            if self.eat(b')') {
                return Some(items);
            }
            self.skip_ws();
            let start = self.i;
            while self.i < self.s.len() && self.s[self.i].is_ascii_digit() {
                self.i += 1;
            }
            items.push(std::str::from_utf8(&self.s[start..self.i]).ok()?.parse().ok()?);
            if !self.eat(b',') {
                self.expect(b')')?;
                return Some(items);
            }
        }
    }
}

/// The header bytes for a float64 (h, w, 4) array, padded to a multiple of 64 bytes.
fn header_bytes(width: u32, height: u32) -> Vec<u8> {
    let mut dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({height}, {width}, 4), }}");
    let unpadded = MAGIC.len() + 2 + 2 + dict.len() + 1;
    dict.extend(std::iter::repeat_n(' ', unpadded.next_multiple_of(64) - unpadded));
    dict.push('\n');
    let mut out = MAGIC.to_vec();
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out
}

/// Writes a mass map as little-endian float64, top row first, atomically;
/// with a frame, its sidecar (see [`super::frame`]) is written together with it.
///
/// # Errors
/// [`FormatError::Write`] naming the `.npy` or its sidecar, whichever cannot be written.
pub fn write(path: &Path, map: &MassMap, frame: Option<&MapFrame>) -> Result<(), FormatError> {
    // A stream has no place for the frame's sidecar.
    let Some(frame) = frame.filter(|_| path.as_os_str() != "-") else {
        return write_atomically(path, |out| write_array(out, map)).map_err(|e| FormatError::write(path, e));
    };
    let sidecar = super::frame::sidecar_for(path);
    let bytes = super::frame::sidecar_bytes(frame, map.width(), map.height());
    let files: Vec<(&Path, Writer<'_>)> =
        vec![(path, Box::new(|out: &mut BufWriter<File>| write_array(out, map))), (&sidecar, bytes_writer(&bytes))];
    write_together(files).map_err(|(p, e)| FormatError::write(&p, e))
}

/// The array's bytes: header, then the rows top-down, converted in parallel batches.
fn write_array(out: &mut impl Write, map: &MassMap) -> std::io::Result<()> {
    let (w, h) = (map.width() as usize, map.height() as usize);
    let row_bytes = w * 32;
    let rows_per_batch = (BATCH_BYTES / row_bytes.max(1)).max(1);
    out.write_all(&header_bytes(map.width(), map.height()))?;
    let mut buf = vec![0u8; rows_per_batch.min(h) * row_bytes];
    let mut file_row = 0;
    while file_row < h {
        let n = rows_per_batch.min(h - file_row);
        let y_low = h - file_row - n;
        let source = &map.cells()[y_low * w..(h - file_row) * w];
        buf[..n * row_bytes].par_chunks_mut(row_bytes).zip(source.par_chunks(w).rev()).for_each(|(bytes, row)| {
            for (b, m) in bytes.chunks_exact_mut(32).zip(row) {
                for (c, v) in b.chunks_exact_mut(8).zip(m.0) {
                    c.copy_from_slice(&v.to_le_bytes());
                }
            }
        });
        out.write_all(&buf[..n * row_bytes])?;
        file_row += n;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_dict_forms() {
        let d =
            parse_header_dict("{'descr': '>f4', 'fortran_order': False, 'shape': (3, 2, 4), }").expect("numpy's form");
        assert_eq!((d.descr.as_str(), d.fortran_order, d.shape), (">f4", false, vec![3, 2, 4]));
        let d = parse_header_dict("{\"shape\": (5,), \"fortran_order\": True, \"descr\": \"<f8\"}")
            .expect("other order, one-element tuple");
        assert_eq!((d.fortran_order, d.shape), (true, vec![5]));
        assert!(parse_header_dict("{'descr': '<f8'").is_none());
        assert!(parse_header_dict("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 1, 4), 'x': 1}").is_none());
    }

    #[test]
    fn header_is_padded_to_64_bytes() {
        for (w, h) in [(1, 1), (10_000, 10_000), (123, 4_567_890)] {
            let b = header_bytes(w, h);
            assert_eq!(b.len() % 64, 0);
            assert_eq!(b.last(), Some(&b'\n'));
        }
    }
}
