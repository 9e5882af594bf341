//! Writing derived maps as an MCAP file that Foxglove, RViz (through
//! rosbag2) and the `mcap` and `rosbags` Python packages open: one
//! `nav_msgs/msg/OccupancyGrid` channel in CDR, with its `ros2msg` schema, and optionally the
//! derived masses as `foxglove_msgs/msg/Grid` messages on a second channel.

use super::foxglove::{grid_cdr, GRID_SCHEMA};
use super::messages::{OccupancyGrid, OCCUPANCY_GRID_SCHEMA};
use crate::map::MassMap;
use std::collections::BTreeMap;
use std::io::Cursor;

/// One map to write: the message, its log time (ns) and, for a Foxglove grid beside it, its masses.
pub struct Stamped<'a> {
    /// The message.
    pub grid: &'a OccupancyGrid,
    /// When it is logged (the input message's log time).
    pub log_time: i64,
    /// The derived masses, written as a `foxglove_msgs/msg/Grid` on the masses topic.
    pub masses: Option<&'a MassMap>,
}

/// The bytes of an MCAP file with `maps` on `topic`, in order, and their masses (where given) on
/// `masses_topic`; the same maps give the same bytes.
///
/// # Errors
/// The `mcap` writer's error (more messages than it can index, say).
pub fn occupancy_mcap(topic: &str, masses_topic: &str, maps: &[Stamped<'_>]) -> Result<Vec<u8>, ::mcap::McapError> {
    let options = ::mcap::WriteOptions::new()
        .profile("ros2")
        .library("gridlore")
        .compression(Some(::mcap::Compression::Zstd))
        // One thread: the same bytes on every machine.
        .compression_threads(0);
    let mut out = options.create(Cursor::new(Vec::new()))?;
    let schema = out.add_schema("nav_msgs/msg/OccupancyGrid", "ros2msg", OCCUPANCY_GRID_SCHEMA.as_bytes())?;
    let channel = out.add_channel(schema, topic, "cdr", &BTreeMap::new())?;
    let grids = match maps.iter().any(|m| m.masses.is_some()) {
        true => {
            let schema = out.add_schema("foxglove_msgs/msg/Grid", "ros2msg", GRID_SCHEMA.as_bytes())?;
            Some(out.add_channel(schema, masses_topic, "cdr", &BTreeMap::new())?)
        }
        false => None,
    };
    for (sequence, m) in maps.iter().enumerate() {
        let time = u64::try_from(m.log_time).unwrap_or(0);
        let header = ::mcap::records::MessageHeader {
            channel_id: channel,
            sequence: u32::try_from(sequence).unwrap_or(u32::MAX),
            log_time: time,
            publish_time: time,
        };
        out.write_to_known_channel(&header, &m.grid.encode_cdr())?;
        if let (Some(channel_id), Some(masses)) = (grids, m.masses) {
            out.write_to_known_channel(
                &::mcap::records::MessageHeader { channel_id, ..header },
                &grid_cdr(m.grid, masses),
            )?;
        }
    }
    out.finish()?;
    Ok(out.into_inner().into_inner())
}
