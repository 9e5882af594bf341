//! MCAP files, read front to back with the `mcap` crate's streaming reader
//! (chunks decompressed as they come: zstd, lz4 or none), so a bag need not
//! fit in memory and the byte offset of a problem is known.

use super::{BagError, Container, Encoding, Location, Message, Sink};
use ::mcap::records::Record;
use ::mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

/// No record (nor decompressed chunk) longer than this is buffered: a corrupt
/// length must not allocate the machine's memory.
const RECORD_LIMIT: usize = 1 << 30;

/// The serialisation an MCAP channel's `message_encoding` names.
fn encoding(name: &str) -> Option<Encoding> {
    match name {
        "cdr" => Some(Encoding::Cdr),
        "ros1" => Some(Encoding::Ros1),
        _ => None,
    }
}

/// Reads every record of the MCAP file at `path` into `sink`.
///
/// # Errors
/// [`BagError::Io`], [`BagError::Corrupt`] at the byte the reader had reached, or what the sink returns.
pub fn read(path: &Path, sink: &mut Sink<'_>) -> Result<(), BagError> {
    let mut file = std::fs::File::open(path).map_err(|source| BagError::Io { path: path.to_path_buf(), source })?;
    read_from(&mut file, path, sink)
}

/// Reads an MCAP stream (`path` names it in errors).
///
/// # Errors
/// As [`read`].
pub fn read_from(source: &mut dyn Read, path: &Path, sink: &mut Sink<'_>) -> Result<(), BagError> {
    let options = LinearReaderOptions::default().with_record_length_limit(RECORD_LIMIT).with_validate_chunk_crcs(true);
    let mut reader = LinearReader::new_with_options(options);
    // Bytes handed to the reader so far: where it stands in the file.
    let mut fed: u64 = 0;
    let corrupt =
        |offset: u64, reason: String| BagError::corrupt(path, Container::Mcap, Location::Byte(offset), reason);
    let mut schemas: HashMap<u16, String> = HashMap::new();
    let mut channels: HashMap<u16, usize> = HashMap::new();
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| corrupt(fed, e.to_string()))? {
            LinearReadEvent::ReadRequest(need) => {
                let n = loop {
                    match source.read(reader.insert(need)) {
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                        other => break other.map_err(|source| BagError::Io { path: path.to_path_buf(), source })?,
                    }
                };
                reader.notify_read(n);
                fed += n as u64;
            }
            LinearReadEvent::Record { opcode, data } => {
                let record = ::mcap::parse_record(opcode, data).map_err(|e| corrupt(fed, e.to_string()))?;
                match record {
                    Record::Schema { header, .. } => {
                        schemas.insert(header.id, header.name);
                    }
                    Record::Channel(c) => {
                        // Schema 0 is "no schema"; a channel naming an unknown one is corrupt.
                        let type_name = match c.schema_id {
                            0 => String::new(),
                            id => schemas.get(&id).cloned().ok_or_else(|| {
                                corrupt(
                                    fed,
                                    format!("channel `{}` names schema {id}, which no record defined", c.topic),
                                )
                            })?,
                        };
                        let i = sink.topic(&c.topic, &type_name, encoding(&c.message_encoding));
                        channels.insert(c.id, i);
                    }
                    Record::Message { header, data } => {
                        let &i = channels.get(&header.channel_id).ok_or_else(|| {
                            corrupt(fed, format!("a message on channel {}, which no record defined", header.channel_id))
                        })?;
                        let time = i64::try_from(header.log_time).unwrap_or(i64::MAX);
                        sink.message(i, Message { time, data: &data, at: Location::Byte(fed) })?;
                    }
                    _ => {}
                }
            }
        }
    }
    Ok(())
}
