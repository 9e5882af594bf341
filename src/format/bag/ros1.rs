//! The ROS 1 serialisation: little-endian, unaligned, strings and arrays led by a
//! `uint32` length, and a `uint32 seq` at the head of every `std_msgs/Header`.

use super::wire::{nanos, utf8, Wire, WireError};

/// Reads one ROS 1 message.
pub struct Ros1Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Ros1Reader<'a> {
    /// A reader at the message's first byte.
    pub fn new(data: &'a [u8]) -> Ros1Reader<'a> {
        Ros1Reader { data, pos: 0 }
    }
}

impl<'a> Wire<'a> for Ros1Reader<'a> {
    fn left(&self) -> usize {
        self.data.len().saturating_sub(self.pos)
    }

    fn offset(&self) -> usize {
        self.pos
    }

    fn take(&mut self, n: usize, _align: usize, field: &'static str) -> Result<&'a [u8], WireError> {
        let short = WireError::Short { offset: self.pos, field };
        let end = self.pos.checked_add(n).ok_or(short.clone())?;
        let bytes = self.data.get(self.pos..end).ok_or(short)?;
        self.pos = end;
        Ok(bytes)
    }

    fn string(&mut self, field: &'static str) -> Result<String, WireError> {
        let n = self.len(1, field)?;
        let bytes = self.take(n, 1, field)?;
        utf8(bytes, field)
    }

    fn time(&mut self, field: &'static str) -> Result<i64, WireError> {
        let sec = self.u32(field)?;
        let nsec = self.u32(field)?;
        Ok(nanos(i64::from(sec), nsec))
    }

    fn header_has_seq(&self) -> bool {
        true
    }

    fn little_endian(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_string_and_time_read_unaligned() {
        let mut b = vec![7, 0, 0, 0, 2, 0, 0, 0, 5, 0, 0, 0, 3, 0, 0, 0];
        b.extend_from_slice(b"map");
        b.push(9);
        let mut r = Ros1Reader::new(&b);
        assert_eq!(r.header(), Ok((2_000_000_005, "map".to_string())));
        assert_eq!(r.take(1, 8, "x"), Ok(&[9u8][..]));
        assert!(matches!(r.u32("y"), Err(WireError::Short { offset: 20, .. })));
    }
}
