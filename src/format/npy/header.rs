//! The `.npy` header: a magic string, a version, a length and one small Python
//! dict literal (`{'descr': '<f8', 'fortran_order': False, 'shape': (h, w, 4), }`).

use crate::format::error::{FormatError, NpyProblem};
use std::io::Read;
use std::path::Path;

const MAGIC: &[u8; 6] = b"\x93NUMPY";

/// The element types read: float64 and float32 masses, either byte order, and uint8 state codes.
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
    /// `|u1`: uint8 state codes, one per cell (numpy writes `|u1`; `<u1`, `>u1`, `=u1` and `u1` are the same).
    U8,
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
            "|u1" | "<u1" | ">u1" | "=u1" | "u1" => Some(Dtype::U8),
            _ => None,
        }
    }

    /// Bytes per element.
    pub fn size(self) -> usize {
        match self {
            Dtype::F64Le | Dtype::F64Be => 8,
            Dtype::F32Le | Dtype::F32Be => 4,
            Dtype::U8 => 1,
        }
    }

    /// Elements per cell: one state code, or four masses.
    pub fn per_cell(self) -> usize {
        if self == Dtype::U8 {
            1
        } else {
            4
        }
    }
}

/// The facts of a `.npy` header.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// The element type, from `descr`.
    pub dtype: Dtype,
    /// Rows: h of the shape (h, w, 4) or (h, w).
    pub height: u32,
    /// Columns: w of the shape (h, w, 4) or (h, w).
    pub width: u32,
    /// Bytes before the data.
    pub data_offset: u64,
}

impl Header {
    /// Whether the file holds state codes (uint8, shape (h, w)) rather than masses.
    pub fn is_codes(&self) -> bool {
        self.dtype == Dtype::U8
    }

    /// Bytes per cell in the file.
    pub fn cell_bytes(&self) -> usize {
        self.dtype.size() * self.dtype.per_cell()
    }

    /// Bytes of the data after the header (fits: [`read_header`] checked it).
    pub fn data_bytes(&self) -> u64 {
        self.height as u64 * self.width as u64 * self.cell_bytes() as u64
    }

    /// Checks a file of `file_len` bytes holds exactly the header and the data.
    ///
    /// # Errors
    /// [`NpyProblem::Truncated`] or [`NpyProblem::TrailingBytes`], naming `path`.
    pub fn check_length(&self, file_len: u64, path: &Path) -> Result<(), FormatError> {
        let expected = self.data_bytes();
        let found = file_len.saturating_sub(self.data_offset);
        if found < expected {
            return Err(FormatError::npy(path, NpyProblem::Truncated { expected, found }));
        }
        if found > expected {
            return Err(FormatError::npy(path, NpyProblem::TrailingBytes { extra: found - expected }));
        }
        Ok(())
    }
}

/// Reads the magic string, version and header dict.
///
/// # Errors
/// [`FormatError::Npy`] for a bad magic string, version, truncated or malformed header, a dtype other than
/// float64/float32/uint8, Fortran order, or a shape other than (h, w, 4) for floats and (h, w) for uint8;
/// [`FormatError::EmptyMap`] for a zero side, [`FormatError::TooLarge`] for a map that cannot be held;
/// [`FormatError::Read`] when reading fails.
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
    let (h, w) = match (dtype, &dict.shape[..]) {
        (Dtype::U8, &[h, w]) => (h, w),
        (Dtype::U8, _) => return Err(err(NpyProblem::BadCodesShape(dict.shape))),
        (_, &[h, w, 4]) => (h, w),
        _ => return Err(err(NpyProblem::BadShape(dict.shape))),
    };
    if w == 0 || h == 0 {
        return Err(FormatError::EmptyMap { path: path.to_path_buf() });
    }
    let too_large = || FormatError::TooLarge { path: path.to_path_buf(), width: w, height: h };
    let (width, height) = (u32::try_from(w).map_err(|_| too_large())?, u32::try_from(h).map_err(|_| too_large())?);
    // In memory a cell takes 32 bytes as masses, 1 as a state; checked, so that no product wraps around.
    let in_memory = if dtype == Dtype::U8 { 1 } else { 32 };
    w.checked_mul(h)
        .and_then(|n| n.checked_mul(in_memory))
        .and_then(|b| usize::try_from(b).ok())
        .ok_or_else(too_large)?;
    Ok(Header { dtype, height, width, data_offset: (6 + 2 + len_size + header_len) as u64 })
}

/// `read_exact`, with `Err(None)` for a file that ends early.
fn read_fully(reader: &mut impl Read, buf: &mut [u8]) -> Result<(), Option<std::io::Error>> {
    reader.read_exact(buf).map_err(|e| (e.kind() != std::io::ErrorKind::UnexpectedEof).then_some(e))
}

/// The header bytes gridlore writes: version 1.0, `descr`, C order, `shape` (its text
/// without parentheses, e.g. `3, 2, 4`), padded so the data start at a multiple of 64 bytes.
pub(crate) fn header_bytes(descr: &str, shape: &str) -> Vec<u8> {
    let mut dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': ({shape}), }}");
    let unpadded = MAGIC.len() + 2 + 2 + dict.len() + 1;
    dict.extend(std::iter::repeat_n(' ', unpadded.next_multiple_of(64) - unpadded));
    dict.push('\n');
    let mut out = MAGIC.to_vec();
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out
}

/// The header of a float64 mass map, (h, w, 4).
pub(crate) fn masses_header(width: u32, height: u32) -> Vec<u8> {
    header_bytes("<f8", &format!("{height}, {width}, 4"))
}

/// The header of a state-code map, uint8 (h, w), as numpy writes it.
pub(crate) fn codes_header(width: u32, height: u32) -> Vec<u8> {
    header_bytes("|u1", &format!("{height}, {width}"))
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
            for b in [masses_header(w, h), codes_header(w, h)] {
                assert_eq!(b.len() % 64, 0);
                assert_eq!(b.last(), Some(&b'\n'));
            }
        }
    }

    #[test]
    fn codes_and_masses_headers_read_back() {
        let path = Path::new("m.npy");
        let codes = read_header(&mut &codes_header(7, 3)[..], path).expect("codes");
        assert_eq!((codes.dtype, codes.width, codes.height, codes.data_offset), (Dtype::U8, 7, 3, 128));
        assert_eq!(codes.data_bytes(), 21);
        let masses = read_header(&mut &masses_header(7, 3)[..], path).expect("masses");
        assert_eq!((masses.dtype, masses.data_bytes()), (Dtype::F64Le, 7 * 3 * 32));
    }
}
