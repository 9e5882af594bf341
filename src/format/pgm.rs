//! Netpbm greyscale pictures (PGM), as ROS map_server uses them: `P5` (binary)
//! and `P2` (ASCII), maxval up to 65535 (two big-endian bytes per pixel above 255).
//!
//! Read here rather than with `image`'s PNM decoder: that decoder rescales samples
//! to 8 or 16 bits when the maxval is anything else (map_server's thresholds apply
//! to value / maxval, which the rescaling rounds), saturates a value above the
//! maxval instead of refusing it, and its errors name no pixel.

use super::error::{FormatError, PgmProblem};
use std::path::Path;

/// A greyscale picture, rows top-down as in the file.
#[derive(Clone, Debug, PartialEq)]
pub struct Pgm {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The header's maximum value (1–65535), the value of white.
    pub maxval: u16,
    /// Grey values row by row, top row first, each at most `maxval`.
    pub pixels: Vec<u16>,
}

impl Pgm {
    /// The value of pixel (`px`, `py`), `py` counted from the top row; panics outside the picture.
    pub fn get(&self, px: u32, py: u32) -> u16 {
        self.pixels[py as usize * self.width as usize + px as usize]
    }
}

/// Reads and decodes the PGM file at `path` ([`decode`]); errors name the file.
///
/// # Errors
/// [`FormatError::NotFound`], [`FormatError::IsDirectory`] or [`FormatError::Read`] for the file, or
/// [`FormatError::Pgm`] with the problem [`decode`] finds.
pub fn read(path: &Path) -> Result<Pgm, FormatError> {
    let bytes = super::read_bytes(path)?;
    decode(&bytes).map_err(|p| FormatError::pgm(path, p))
}

/// Decodes `P5` or `P2` bytes: width, height and maxval (`#` comments allowed), then
/// width × height values; bytes after them are ignored.
///
/// # Errors
/// [`PgmProblem::BadMagic`] unless it starts with `P5` or `P2`; [`PgmProblem::BadHeaderNumber`] or
/// [`PgmProblem::BadMaxval`] for a bad header; [`PgmProblem::Truncated`] for too few pixels;
/// [`PgmProblem::ValueAboveMaxval`] or [`PgmProblem::BadAsciiPixel`] naming the first bad pixel.
pub fn decode(bytes: &[u8]) -> Result<Pgm, PgmProblem> {
    let ascii = match bytes.get(..2) {
        Some(b"P5") => false,
        Some(b"P2") => true,
        _ => return Err(PgmProblem::BadMagic),
    };
    let mut pos = 2;
    let width = header_number(bytes, &mut pos, "width")?;
    let height = header_number(bytes, &mut pos, "height")?;
    let maxval = header_number(bytes, &mut pos, "maxval")?;
    if !(1..=65535).contains(&maxval) {
        return Err(PgmProblem::BadMaxval(maxval));
    }
    let (Ok(width), Ok(height)) = (u32::try_from(width), u32::try_from(height)) else {
        return Err(PgmProblem::BadHeaderNumber("width and height below 2^32"));
    };
    let maxval = maxval as u16;
    let n = width as u64 * height as u64;
    let pixels = if ascii {
        ascii_pixels(bytes, pos, width, n, maxval)?
    } else {
        // Exactly one whitespace byte separates the header from binary data.
        binary_pixels(&bytes[(pos + 1).min(bytes.len())..], width, n, maxval)?
    };
    Ok(Pgm { width, height, maxval, pixels })
}

/// Skips whitespace and `#` comments, then reads a decimal number.
fn header_number(bytes: &[u8], pos: &mut usize, what: &'static str) -> Result<u64, PgmProblem> {
    skip_blank(bytes, pos);
    let start = *pos;
    while *pos < bytes.len() && bytes[*pos].is_ascii_digit() {
        *pos += 1;
    }
    std::str::from_utf8(&bytes[start..*pos]).ok().and_then(|s| s.parse().ok()).ok_or(PgmProblem::BadHeaderNumber(what))
}

fn skip_blank(bytes: &[u8], pos: &mut usize) {
    while *pos < bytes.len() {
        match bytes[*pos] {
            b'#' => {
                while *pos < bytes.len() && bytes[*pos] != b'\n' {
                    *pos += 1;
                }
            }
            b if b.is_ascii_whitespace() => *pos += 1,
            _ => break,
        }
    }
}

fn check(value: u32, i: u64, width: u32, maxval: u16) -> Result<u16, PgmProblem> {
    if value > maxval as u32 {
        return Err(PgmProblem::ValueAboveMaxval {
            px: (i % width as u64) as u32,
            py: (i / width as u64) as u32,
            value,
            maxval: maxval as u32,
        });
    }
    Ok(value as u16)
}

fn binary_pixels(data: &[u8], width: u32, n: u64, maxval: u16) -> Result<Vec<u16>, PgmProblem> {
    let size = if maxval > 255 { 2 } else { 1 };
    let available = data.len() as u64 / size;
    if available < n {
        return Err(PgmProblem::Truncated { expected: n, found: available });
    }
    data.chunks_exact(size as usize)
        .take(n as usize)
        .enumerate()
        .map(|(i, c)| {
            let v = if size == 2 { u16::from_be_bytes([c[0], c[1]]) as u32 } else { c[0] as u32 };
            check(v, i as u64, width, maxval)
        })
        .collect()
}

fn ascii_pixels(bytes: &[u8], mut pos: usize, width: u32, n: u64, maxval: u16) -> Result<Vec<u16>, PgmProblem> {
    // Each ASCII pixel takes at least two bytes (a digit and a separator), so
    // the file's size bounds what a header claiming billions of pixels can need.
    let mut pixels = Vec::with_capacity(n.min(bytes.len().saturating_sub(pos) as u64 / 2 + 1) as usize);
    for i in 0..n {
        skip_blank(bytes, &mut pos);
        if pos >= bytes.len() {
            return Err(PgmProblem::Truncated { expected: n, found: i });
        }
        let start = pos;
        while pos < bytes.len() && bytes[pos].is_ascii_digit() {
            pos += 1;
        }
        let value: u32 = std::str::from_utf8(&bytes[start..pos])
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or(PgmProblem::BadAsciiPixel { px: (i % width as u64) as u32, py: (i / width as u64) as u32 })?;
        pixels.push(check(value, i, width, maxval)?);
    }
    Ok(pixels)
}

/// The `P5` bytes of an 8-bit picture given top row first.
pub fn encode_p5(width: u32, height: u32, pixels: &[u8]) -> Vec<u8> {
    let mut out = format!("P5\n{width} {height}\n255\n").into_bytes();
    out.extend_from_slice(pixels);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_with_comments_and_16_bit_binary() {
        let p = decode(b"P2\n# made by hand\n2 1\n# max\n1000\n0 1000\n").expect("valid");
        assert_eq!(p.pixels, vec![0, 1000]);
        let mut bin = b"P5 1 2 65535\n".to_vec();
        bin.extend_from_slice(&[0x01, 0x02, 0xff, 0xff]);
        let p = decode(&bin).expect("valid");
        assert_eq!((p.width, p.height, p.pixels), (1, 2, vec![0x0102, 0xffff]));
    }

    #[test]
    fn problems() {
        assert_eq!(decode(b"P6 1 1 255\n\0"), Err(PgmProblem::BadMagic));
        assert_eq!(decode(b"P5 2 2 255\n\0\0\0"), Err(PgmProblem::Truncated { expected: 4, found: 3 }));
        assert!(matches!(decode(b"P2 2 1 10\n3 11\n"), Err(PgmProblem::ValueAboveMaxval { px: 1, py: 0, .. })));
    }
}
