//! What the message decoders share: the primitive reads of a serialisation
//! (CDR in [`super::cdr`], ROS 1 in [`super::ros1`]) and its errors. Every
//! length is checked against the bytes left before anything is allocated.

/// A message's bytes end early or hold an impossible length.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum WireError {
    /// The message ends before a field: a truncated or corrupt message.
    #[error("the message ends at byte {offset} while reading {field}")]
    Short {
        /// Byte offset in the message where the field starts.
        offset: usize,
        /// The field being read.
        field: &'static str,
    },
    /// A sequence or string longer than the bytes left.
    #[error("`{field}` at byte {offset} claims {count} elements, more than the {left} bytes left hold")]
    TooLong {
        /// Byte offset in the message of the length.
        offset: usize,
        /// The field.
        field: &'static str,
        /// The length as stored.
        count: u64,
        /// Bytes left in the message.
        left: usize,
    },
    /// The CDR encapsulation header names a representation gridlore does not read.
    #[error("CDR representation {0:#06x} is not plain CDR (only 0x0000, 0x0001, 0x0006, 0x0007 are read)")]
    Representation(u16),
    /// An `OccupancyGrid` whose data is not `width × height` cells.
    #[error("the grid is {width} × {height} cells but its data holds {count}")]
    Cells {
        /// `info.width`.
        width: u32,
        /// `info.height`.
        height: u32,
        /// The length of `data`.
        count: usize,
    },
    /// A string is not UTF-8.
    #[error("`{0}` is not UTF-8")]
    NotUtf8(&'static str),
}

/// The primitive reads message decoding needs, in one serialisation.
pub trait Wire<'a> {
    /// Bytes left in the message.
    fn left(&self) -> usize;
    /// Where the next read starts, in bytes from the message's first byte.
    fn offset(&self) -> usize;
    /// `n` bytes, aligned to `align` first (CDR; ROS 1 does not align).
    fn take(&mut self, n: usize, align: usize, field: &'static str) -> Result<&'a [u8], WireError>;
    /// A string: CDR stores a trailing NUL in its length, ROS 1 does not.
    fn string(&mut self, field: &'static str) -> Result<String, WireError>;
    /// `builtin_interfaces/Time` (ROS 2: int32 sec, uint32 nanosec) or ROS 1 `time` (uint32, uint32), in nanoseconds.
    fn time(&mut self, field: &'static str) -> Result<i64, WireError>;
    /// Whether the ROS 1 `uint32 seq` leads every `std_msgs/Header`.
    fn header_has_seq(&self) -> bool;
    /// Whether numbers are little-endian.
    fn little_endian(&self) -> bool;

    /// A `uint32`.
    fn u32(&mut self, field: &'static str) -> Result<u32, WireError> {
        let b = self.take(4, 4, field)?;
        let b = [b[0], b[1], b[2], b[3]];
        Ok(if self.little_endian() { u32::from_le_bytes(b) } else { u32::from_be_bytes(b) })
    }

    /// An `int32`.
    fn i32(&mut self, field: &'static str) -> Result<i32, WireError> {
        self.u32(field).map(|v| i32::from_ne_bytes(v.to_ne_bytes()))
    }

    /// A `float32`.
    fn f32(&mut self, field: &'static str) -> Result<f32, WireError> {
        self.u32(field).map(f32::from_bits)
    }

    /// A `float64`.
    fn f64(&mut self, field: &'static str) -> Result<f64, WireError> {
        let b = self.take(8, 8, field)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_bits(if self.little_endian() { u64::from_le_bytes(a) } else { u64::from_be_bytes(a) }))
    }

    /// The length of a sequence of `element` bytes per element, checked against the bytes left.
    fn len(&mut self, element: usize, field: &'static str) -> Result<usize, WireError> {
        let offset = self.offset();
        let count = self.u32(field)?;
        let left = self.left();
        match (count as usize).checked_mul(element) {
            Some(bytes) if bytes <= left => Ok(count as usize),
            _ => Err(WireError::TooLong { offset, field, count: u64::from(count), left }),
        }
    }

    /// A `float32[]`.
    fn f32s(&mut self, field: &'static str) -> Result<Vec<f32>, WireError> {
        let n = self.len(4, field)?;
        let little = self.little_endian();
        let b = self.take(n * 4, 4, field)?;
        Ok(b.chunks_exact(4)
            .map(|c| {
                let a = [c[0], c[1], c[2], c[3]];
                f32::from_bits(if little { u32::from_le_bytes(a) } else { u32::from_be_bytes(a) })
            })
            .collect())
    }

    /// A `std_msgs/Header`: its stamp (ns) and frame.
    fn header(&mut self) -> Result<(i64, String), WireError> {
        if self.header_has_seq() {
            self.u32("header.seq")?;
        }
        let stamp = self.time("header.stamp")?;
        let frame = self.string("header.frame_id")?;
        Ok((stamp, frame))
    }
}

/// Seconds and nanoseconds as nanoseconds (no overflow: |sec| < 2^32).
pub fn nanos(sec: i64, nsec: u32) -> i64 {
    sec * 1_000_000_000 + i64::from(nsec)
}

/// The bytes of a string field as text.
pub fn utf8(bytes: &[u8], field: &'static str) -> Result<String, WireError> {
    String::from_utf8(bytes.to_vec()).map_err(|_| WireError::NotUtf8(field))
}
