//! The bag reader on db3 containers (the magic bytes put in front of every
//! input, so that all of them reach this container's reader): no input may panic, abort or
//! allocate beyond the readers' limits; decoding every message of the topics
//! gridlore reads must not either.
#![no_main]

use gridlore::format::bag::{self, messages, Encoding};
use libfuzzer_sys::fuzz_target;
use std::io::Write;

fuzz_target!(|data: &[u8]| {
    let Ok(mut file) = tempfile::Builder::new().suffix(".db3").tempfile() else { return };
    let magic: &[u8] = b"SQLite format 3\0";
    let body = data.strip_prefix(magic).unwrap_or(data);
    if file.write_all(magic).is_err() || file.write_all(body).is_err() || file.flush().is_err() {
        return;
    }
    let _ = bag::read(file.path(), &|_| true, &mut |topic, m| {
        let encoding = topic.encoding.unwrap_or(Encoding::Cdr);
        let _ = messages::LaserScan::decode(m.data, encoding);
        let _ = messages::Transform::decode_all(m.data, encoding);
        let _ = messages::OccupancyGrid::decode(m.data, encoding);
        Ok(())
    });
});
