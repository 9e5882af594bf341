//! Writing derived maps as an MCAP file that Foxglove, RViz (through
//! rosbag2) and the `mcap` and `rosbags` Python packages open: one
//! `nav_msgs/msg/OccupancyGrid` channel in CDR, with its `ros2msg` schema.

use super::messages::{OccupancyGrid, OCCUPANCY_GRID_SCHEMA};
use std::collections::BTreeMap;
use std::io::Cursor;

/// One map to write: the message and its log time (ns).
pub struct Stamped<'a> {
    /// The message.
    pub grid: &'a OccupancyGrid,
    /// When it is logged (the input message's log time).
    pub log_time: i64,
}

/// The bytes of an MCAP file with `maps` on `topic`, in order; the same maps give the same bytes.
///
/// # Errors
/// The `mcap` writer's error (more messages than it can index, say).
pub fn occupancy_mcap(topic: &str, maps: &[Stamped<'_>]) -> Result<Vec<u8>, ::mcap::McapError> {
    let options = ::mcap::WriteOptions::new()
        .profile("ros2")
        .library("gridlore")
        .compression(Some(::mcap::Compression::Zstd))
        // One thread: the same bytes on every machine.
        .compression_threads(0);
    let mut out = options.create(Cursor::new(Vec::new()))?;
    let schema = out.add_schema("nav_msgs/msg/OccupancyGrid", "ros2msg", OCCUPANCY_GRID_SCHEMA.as_bytes())?;
    let channel = out.add_channel(schema, topic, "cdr", &BTreeMap::new())?;
    for (sequence, m) in maps.iter().enumerate() {
        let time = u64::try_from(m.log_time).unwrap_or(0);
        let header = ::mcap::records::MessageHeader {
            channel_id: channel,
            sequence: u32::try_from(sequence).unwrap_or(u32::MAX),
            log_time: time,
            publish_time: time,
        };
        out.write_to_known_channel(&header, &m.grid.encode_cdr())?;
    }
    out.finish()?;
    Ok(out.into_inner().into_inner())
}
