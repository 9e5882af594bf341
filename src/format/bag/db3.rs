//! ROS 2's SQLite bags (`.db3`): the `topics` table names each topic's type
//! and serialisation, the `messages` table holds the messages, read in time order.

use super::{BagError, Container, Encoding, Location, Message, Sink};
use rusqlite::{Connection, OpenFlags};
use std::collections::HashMap;
use std::path::Path;

/// Reads every message of the `.db3` file at `path` into `sink`, by timestamp.
///
/// # Errors
/// [`BagError::Corrupt`] when SQLite cannot open or read the file (or it lacks rosbag2's tables), or what the sink
/// returns.
pub fn read(path: &Path, sink: &mut Sink<'_>) -> Result<(), BagError> {
    check_length(path)?;
    let fail = |at: Location| move |e: rusqlite::Error| BagError::corrupt(path, Container::Sqlite, at, e.to_string());
    let start = Location::Row(0);
    // Read-only and immutable: nothing (no journal, no lock file) is written beside the bag.
    let uri = format!("file:{}?immutable=1", uri_path(path));
    let flags = OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_URI | OpenFlags::SQLITE_OPEN_NO_MUTEX;
    let db = Connection::open_with_flags(uri, flags).map_err(fail(start))?;
    let mut topics: HashMap<i64, usize> = HashMap::new();
    {
        let mut query = db.prepare("SELECT id, name, type, serialization_format FROM topics").map_err(fail(start))?;
        let mut rows = query.query([]).map_err(fail(start))?;
        while let Some(row) = rows.next().map_err(fail(start))? {
            let id: i64 = row.get(0).map_err(fail(start))?;
            let name: String = row.get(1).map_err(fail(start))?;
            let type_name: String = row.get(2).map_err(fail(start))?;
            let format: String = row.get(3).map_err(fail(start))?;
            let encoding = (format == "cdr").then_some(Encoding::Cdr);
            topics.insert(id, sink.topic(&name, &type_name, encoding));
        }
    }
    let mut query =
        db.prepare("SELECT id, topic_id, timestamp, data FROM messages ORDER BY timestamp, id").map_err(fail(start))?;
    let mut rows = query.query([]).map_err(fail(start))?;
    let mut last = start;
    while let Some(row) = rows.next().map_err(fail(last))? {
        let id: i64 = row.get(0).map_err(fail(last))?;
        last = Location::Row(id);
        let topic_id: i64 = row.get(1).map_err(fail(last))?;
        let time: i64 = row.get(2).map_err(fail(last))?;
        let data = row.get_ref(3).map_err(fail(last))?.as_blob().map_err(|e| fail(last)(e.into()))?;
        let &i = topics.get(&topic_id).ok_or_else(|| {
            BagError::corrupt(
                path,
                Container::Sqlite,
                last,
                format!("the message names topic {topic_id}, which is not in table `topics`"),
            )
        })?;
        sink.message(i, Message { time, data, at: last })?;
    }
    Ok(())
}

/// Fails on a file shorter than the pages its header counts: SQLite reads a
/// cut file whose lost pages are free without a word, and a bag cut short must
/// not pass for a shorter recording.
fn check_length(path: &Path) -> Result<(), BagError> {
    let io = |source| BagError::Io { path: path.to_path_buf(), source };
    let mut file = std::fs::File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    let mut header = [0u8; 100];
    let short =
        || BagError::corrupt(path, Container::Sqlite, Location::Byte(len), "the file ends inside the SQLite header");
    std::io::Read::read_exact(&mut file, &mut header).map_err(|_| short())?;
    let be32 = |at: usize| u32::from_be_bytes([header[at], header[at + 1], header[at + 2], header[at + 3]]);
    let page_size = match u16::from_be_bytes([header[16], header[17]]) {
        1 => 65536,
        n => u64::from(n),
    };
    // The page count is valid when the change counter matches "version-valid-for" (SQLite's file format, §1.3.7).
    let pages = u64::from(be32(28));
    if be32(24) == be32(92) && pages > 0 && page_size * pages > len {
        return Err(BagError::corrupt(
            path,
            Container::Sqlite,
            Location::Byte(len),
            format!("its header counts {pages} pages of {page_size} bytes, {} bytes, but the file has {len}: it was cut short", page_size * pages),
        ));
    }
    Ok(())
}

/// A path as the path part of an SQLite URI: `%`, `?` and `#` escaped.
fn uri_path(path: &Path) -> String {
    let mut out = String::new();
    for c in path.to_string_lossy().chars() {
        match c {
            '%' => out.push_str("%25"),
            '?' => out.push_str("%3f"),
            '#' => out.push_str("%23"),
            c => out.push(c),
        }
    }
    out
}
