//! CDR, the serialisation of ROS 2 messages: a 4-byte encapsulation header
//! (representation and options), then fields aligned to their size relative
//! to the end of that header (at most 4 for XCDR2). Written by hand: the few
//! messages gridlore reads and writes need only primitives, strings and sequences.

use super::wire::{nanos, utf8, Wire, WireError};

/// Reads one CDR message.
pub struct CdrReader<'a> {
    data: &'a [u8],
    pos: usize,
    little: bool,
    max_align: usize,
}

impl<'a> CdrReader<'a> {
    /// Reads the encapsulation header of `data`.
    ///
    /// # Errors
    /// A message shorter than the header, or a representation other than plain CDR or XCDR2 (either byte order).
    pub fn new(data: &'a [u8]) -> Result<CdrReader<'a>, WireError> {
        let Some(head) = data.get(..4) else {
            return Err(WireError::Short { offset: 0, field: "the CDR encapsulation header" });
        };
        let kind = u16::from_be_bytes([head[0], head[1]]);
        let (little, max_align) = match kind {
            0x0000 => (false, 8),
            0x0001 => (true, 8),
            0x0006 => (false, 4),
            0x0007 => (true, 4),
            other => return Err(WireError::Representation(other)),
        };
        Ok(CdrReader { data, pos: 4, little, max_align })
    }
}

impl<'a> Wire<'a> for CdrReader<'a> {
    fn left(&self) -> usize {
        self.data.len().saturating_sub(self.pos)
    }

    fn offset(&self) -> usize {
        self.pos
    }

    fn take(&mut self, n: usize, align: usize, field: &'static str) -> Result<&'a [u8], WireError> {
        let align = align.clamp(1, self.max_align);
        let start = 4 + (self.pos - 4).next_multiple_of(align);
        let short = WireError::Short { offset: self.pos, field };
        let end = start.checked_add(n).ok_or(short.clone())?;
        let bytes = self.data.get(start..end).ok_or(short)?;
        self.pos = end;
        Ok(bytes)
    }

    fn string(&mut self, field: &'static str) -> Result<String, WireError> {
        let n = self.len(1, field)?;
        let bytes = self.take(n, 1, field)?;
        // The length counts the trailing NUL.
        let text = bytes.strip_suffix(&[0]).unwrap_or(bytes);
        utf8(text, field)
    }

    fn time(&mut self, field: &'static str) -> Result<i64, WireError> {
        let sec = self.i32(field)?;
        let nsec = self.u32(field)?;
        Ok(nanos(i64::from(sec), nsec))
    }

    fn header_has_seq(&self) -> bool {
        false
    }

    fn little_endian(&self) -> bool {
        self.little
    }
}

/// Writes one little-endian plain CDR message.
pub struct CdrWriter {
    bytes: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> CdrWriter {
        CdrWriter::new()
    }
}

impl CdrWriter {
    /// A message with its encapsulation header (CDR_LE, no options).
    pub fn new() -> CdrWriter {
        CdrWriter { bytes: vec![0, 1, 0, 0] }
    }

    fn align(&mut self, n: usize) {
        let aligned = 4 + (self.bytes.len() - 4).next_multiple_of(n);
        self.bytes.resize(aligned, 0);
    }

    /// A `uint8`.
    pub fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }

    /// A `uint32`.
    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// An `int32`.
    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float32`.
    pub fn f32(&mut self, v: f32) {
        self.u32(v.to_bits());
    }

    /// A `float64`.
    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A string (its length counts the trailing NUL).
    pub fn string(&mut self, s: &str) {
        self.u32(u32::try_from(s.len() + 1).unwrap_or(u32::MAX));
        self.bytes.extend_from_slice(s.as_bytes());
        self.bytes.push(0);
    }

    /// A `builtin_interfaces/Time` from nanoseconds.
    pub fn time(&mut self, ns: i64) {
        let sec = ns.div_euclid(1_000_000_000);
        self.i32(i32::try_from(sec).unwrap_or(if sec < 0 { i32::MIN } else { i32::MAX }));
        self.u32(ns.rem_euclid(1_000_000_000) as u32);
    }

    /// A byte sequence (`int8[]`, `uint8[]`).
    pub fn bytes(&mut self, b: &[u8]) {
        self.u32(u32::try_from(b.len()).unwrap_or(u32::MAX));
        self.bytes.extend_from_slice(b);
    }

    /// The message.
    pub fn finish(self) -> Vec<u8> {
        self.bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_fields_read_back_with_alignment() {
        let mut w = CdrWriter::new();
        w.string("map");
        w.f64(1.5);
        w.f32(-2.0);
        w.bytes(&[1, 2, 255]);
        w.time(-1);
        let bytes = w.finish();
        // "map\0" is 4 + 4 bytes, then padding to 8 relative to the header.
        assert_eq!(bytes.len(), 4 + 8 + 8 + 4 + 4 + 3 + 1 + 8);
        let mut r = CdrReader::new(&bytes).expect("plain CDR");
        assert_eq!(r.string("s"), Ok("map".to_string()));
        assert_eq!(r.f64("d"), Ok(1.5));
        assert_eq!(r.f32("f"), Ok(-2.0));
        let n = r.len(1, "b").expect("fits");
        assert_eq!(r.take(n, 1, "b"), Ok(&[1u8, 2, 255][..]));
        assert_eq!(r.time("t"), Ok(-1));
        assert_eq!(r.left(), 0);
    }

    #[test]
    fn short_and_overlong_messages_are_errors() {
        assert!(matches!(CdrReader::new(&[0, 1]), Err(WireError::Short { .. })));
        assert_eq!(CdrReader::new(&[0, 2, 0, 0]).err(), Some(WireError::Representation(2)));
        let mut r = CdrReader::new(&[0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f, 1]).expect("header");
        assert!(matches!(r.f32s("ranges"), Err(WireError::TooLong { count: 0x7fff_ffff, .. })));
        let mut r = CdrReader::new(&[0, 1, 0, 0, 1, 2]).expect("header");
        assert_eq!(r.u32("x"), Err(WireError::Short { offset: 4, field: "x" }));
    }
}
