//! ROS 1 bags (format 2.0), read front to back: after the `#ROSBAG V2.0`
//! line, records of a header (`name=value` fields) and data; chunks hold
//! connection and message records, uncompressed or compressed with bz2 or lz4.
//! Written by hand rather than with the `rosbag` crate, which memory-maps the
//! file and panics on some corrupt index records.

use super::{BagError, Container, Encoding, Location, Message, Sink};
use std::collections::HashMap;
use std::io::{BufReader, Read};
use std::path::Path;

const MAGIC: &[u8] = b"#ROSBAG V2.0\n";
/// No chunk decompresses to more than this: a corrupt size must not allocate the machine's memory.
const CHUNK_LIMIT: u64 = 1 << 30;

const OP_MESSAGE: u8 = 0x02;
const OP_BAG_HEADER: u8 = 0x03;
const OP_CHUNK: u8 = 0x05;
const OP_CONNECTION: u8 = 0x07;

/// One record's header fields.
struct Fields<'a>(Vec<(&'a [u8], &'a [u8])>);

impl<'a> Fields<'a> {
    fn parse(header: &'a [u8]) -> Result<Fields<'a>, String> {
        let mut fields = Vec::new();
        let mut rest = header;
        while !rest.is_empty() {
            let (len, tail) = split_u32(rest).ok_or("a header field's length is cut short")?;
            let field = tail.get(..len as usize).ok_or("a header field runs past its header")?;
            let eq = field.iter().position(|&b| b == b'=').ok_or("a header field has no `=`")?;
            fields.push((&field[..eq], &field[eq + 1..]));
            rest = &tail[len as usize..];
        }
        Ok(Fields(fields))
    }

    fn get(&self, name: &str) -> Option<&'a [u8]> {
        self.0.iter().find(|(k, _)| *k == name.as_bytes()).map(|(_, v)| *v)
    }

    fn u32(&self, name: &str) -> Result<u32, String> {
        match self.get(name) {
            Some(&[a, b, c, d]) => Ok(u32::from_le_bytes([a, b, c, d])),
            _ => Err(format!("the header lacks a 4-byte `{name}`")),
        }
    }

    fn text(&self, name: &str) -> Result<String, String> {
        let v = self.get(name).ok_or_else(|| format!("the header lacks `{name}`"))?;
        String::from_utf8(v.to_vec()).map_err(|_| format!("`{name}` is not UTF-8"))
    }
}

fn split_u32(b: &[u8]) -> Option<(u32, &[u8])> {
    let (head, tail) = b.split_first_chunk::<4>()?;
    Some((u32::from_le_bytes(*head), tail))
}

/// The state of a read: connections by id.
struct Reader<'p, 's, 'w> {
    path: &'p Path,
    /// The file's length: the bag header's index must lie within it.
    len: u64,
    sink: &'s mut Sink<'w>,
    connections: HashMap<u32, usize>,
}

impl Reader<'_, '_, '_> {
    fn corrupt(&self, at: u64, reason: impl Into<String>) -> BagError {
        BagError::corrupt(self.path, Container::Ros1, Location::Byte(at), reason)
    }

    /// Handles one record (top-level, or inside the chunk at `at`).
    fn record(&mut self, header: &[u8], data: &[u8], at: u64) -> Result<(), BagError> {
        let fields = Fields::parse(header).map_err(|r| self.corrupt(at, r))?;
        let op = match fields.get("op") {
            Some(&[op]) => op,
            _ => return Err(self.corrupt(at, "a record without a one-byte `op`")),
        };
        match op {
            OP_CONNECTION => {
                let conn = fields.u32("conn").map_err(|r| self.corrupt(at, r))?;
                let topic = fields.text("topic").map_err(|r| self.corrupt(at, r))?;
                let definition =
                    Fields::parse(data).map_err(|r| self.corrupt(at, format!("connection {conn}: {r}")))?;
                let type_name =
                    definition.text("type").map_err(|r| self.corrupt(at, format!("connection {conn}: {r}")))?;
                let i = self.sink.topic(&topic, &type_name, Some(Encoding::Ros1));
                self.connections.insert(conn, i);
            }
            OP_MESSAGE => {
                let conn = fields.u32("conn").map_err(|r| self.corrupt(at, r))?;
                let time = match fields.get("time") {
                    Some(&[a, b, c, d, e, f, g, h]) => super::wire::nanos(
                        i64::from(u32::from_le_bytes([a, b, c, d])),
                        u32::from_le_bytes([e, f, g, h]),
                    ),
                    _ => return Err(self.corrupt(at, "a message record without an 8-byte `time`")),
                };
                let &i = self.connections.get(&conn).ok_or_else(|| {
                    self.corrupt(at, format!("a message on connection {conn}, which no record defined"))
                })?;
                self.sink.message(i, Message { time, data, at: Location::Byte(at) })?;
            }
            OP_CHUNK => {
                let compression = fields.text("compression").map_err(|r| self.corrupt(at, r))?;
                let size = u64::from(fields.u32("size").map_err(|r| self.corrupt(at, r))?);
                if size > CHUNK_LIMIT {
                    return Err(self.corrupt(at, format!("a chunk of {size} bytes, more than gridlore reads")));
                }
                let plain = self.decompress(&compression, data, size, at)?;
                let mut rest = plain.as_slice();
                while !rest.is_empty() {
                    let (header, data, tail) =
                        split_record(rest).map_err(|r| self.corrupt(at, format!("in the chunk: {r}")))?;
                    self.record(header, data, at)?;
                    rest = tail;
                }
            }
            OP_BAG_HEADER => {
                // The index is written last: a bag cut short has lost it (rosbag's "unindexed bag").
                let index = match fields.get("index_pos") {
                    Some(&[a, b, c, d, e, f, g, h]) => u64::from_le_bytes([a, b, c, d, e, f, g, h]),
                    _ => return Err(self.corrupt(at, "the bag header lacks an 8-byte `index_pos`")),
                };
                if index == 0 || index > self.len {
                    return Err(self.corrupt(
                        at,
                        format!("its index should start at byte {index}, but the file has {} bytes: it was cut short or never closed", self.len),
                    ));
                }
            }
            // Index data and chunk info: what a linear read does not need.
            _ => {}
        }
        Ok(())
    }

    fn decompress(&self, compression: &str, data: &[u8], size: u64, at: u64) -> Result<Vec<u8>, BagError> {
        let mut out = Vec::new();
        let read = match compression {
            "none" => {
                out.extend_from_slice(data);
                Ok(out.len())
            }
            "bz2" => bzip2::read::BzDecoder::new(data).take(size + 1).read_to_end(&mut out),
            "lz4" => lz4::Decoder::new(data).and_then(|d| d.take(size + 1).read_to_end(&mut out)),
            other => {
                return Err(self.corrupt(at, format!("chunk compression `{other}` (gridlore reads none, bz2 and lz4)")))
            }
        };
        match read {
            Ok(n) if n as u64 == size => Ok(out),
            Ok(n) => {
                Err(self.corrupt(at, format!("the chunk decompresses to {n} bytes, not the {size} its header says")))
            }
            Err(e) => Err(self.corrupt(at, format!("the {compression} chunk does not decompress: {e}"))),
        }
    }
}

/// A record's header, its data, and the bytes after it.
type Split<'a> = (&'a [u8], &'a [u8], &'a [u8]);

/// A record at the front of `b`: its header, data and what follows.
fn split_record(b: &[u8]) -> Result<Split<'_>, &'static str> {
    let (hlen, rest) = split_u32(b).ok_or("a record's header length is cut short")?;
    let header = rest.get(..hlen as usize).ok_or("a record's header runs past the end")?;
    let (dlen, rest) = split_u32(&rest[hlen as usize..]).ok_or("a record's data length is cut short")?;
    let data = rest.get(..dlen as usize).ok_or("a record's data runs past the end")?;
    Ok((header, data, &rest[dlen as usize..]))
}

/// Reads `n` bytes, or says how many were there.
fn read_exact(r: &mut impl Read, n: u64) -> std::io::Result<Result<Vec<u8>, u64>> {
    let mut buf = Vec::new();
    let got = r.take(n).read_to_end(&mut buf)? as u64;
    Ok(if got == n { Ok(buf) } else { Err(got) })
}

/// Reads every record of the ROS 1 bag at `path` into `sink`.
///
/// # Errors
/// [`BagError::Io`], [`BagError::Corrupt`] with the offset of the record at fault, or what the sink returns.
pub fn read(path: &Path, sink: &mut Sink<'_>) -> Result<(), BagError> {
    let io = |source| BagError::Io { path: path.to_path_buf(), source };
    let file = std::fs::File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    let mut file = BufReader::new(file);
    let mut reader = Reader { path, len, sink, connections: HashMap::new() };
    match read_exact(&mut file, MAGIC.len() as u64).map_err(io)? {
        Ok(magic) if magic == MAGIC => {}
        _ => return Err(reader.corrupt(0, "the file does not start with `#ROSBAG V2.0`")),
    }
    let mut at = MAGIC.len() as u64;
    while at < len {
        let start = at;
        let field = |what: &str, at: &mut u64, file: &mut BufReader<std::fs::File>| -> Result<Vec<u8>, BagError> {
            let n = match read_exact(file, 4).map_err(io)? {
                Ok(b) => u64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                Err(_) => {
                    return Err(BagError::corrupt(
                        path,
                        Container::Ros1,
                        Location::Byte(start),
                        format!("the file ends inside the record's {what} length"),
                    ))
                }
            };
            *at += 4;
            if n > len - *at {
                return Err(BagError::corrupt(
                    path,
                    Container::Ros1,
                    Location::Byte(start),
                    format!("the record's {what} of {n} bytes runs past the end of the file ({} bytes)", len),
                ));
            }
            let bytes = read_exact(file, n).map_err(io)?.map_err(|got| {
                BagError::corrupt(
                    path,
                    Container::Ros1,
                    Location::Byte(start),
                    format!("the file ends after {got} of the {n} bytes of the record's {what}"),
                )
            })?;
            *at += n;
            Ok(bytes)
        };
        let header = field("header", &mut at, &mut file)?;
        let data = field("data", &mut at, &mut file)?;
        reader.record(&header, &data, start)?;
    }
    Ok(())
}
