//! The three message types gridlore reads from bags, decoded from either
//! serialisation: `sensor_msgs/LaserScan`, `tf2_msgs/TFMessage` (also ROS 1's
//! `tf/tfMessage`, the same layout) and `nav_msgs/OccupancyGrid`, which it also writes.

use super::cdr::{CdrReader, CdrWriter};
use super::ros1::Ros1Reader;
use super::wire::{Wire, WireError};
use super::Encoding;

/// `sensor_msgs/LaserScan`, the fields gridlore uses.
#[derive(Clone, Debug, PartialEq)]
pub struct LaserScan {
    /// `header.stamp`, nanoseconds.
    pub stamp: i64,
    /// `header.frame_id`: the laser's frame.
    pub frame_id: String,
    /// Angle of the first beam (rad).
    pub angle_min: f32,
    /// Angle between beams (rad).
    pub angle_increment: f32,
    /// Readings below this are not valid.
    pub range_min: f32,
    /// Readings above this are not valid.
    pub range_max: f32,
    /// The ranges (m).
    pub ranges: Vec<f32>,
}

/// One `geometry_msgs/TransformStamped`: the pose of `child` in `parent`.
#[derive(Clone, Debug, PartialEq)]
pub struct Transform {
    /// `header.stamp`, nanoseconds.
    pub stamp: i64,
    /// `header.frame_id`.
    pub parent: String,
    /// `child_frame_id`.
    pub child: String,
    /// Translation (m).
    pub translation: [f64; 3],
    /// Rotation quaternion `[x, y, z, w]`.
    pub rotation: [f64; 4],
}

/// `nav_msgs/OccupancyGrid`.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyGrid {
    /// `header.stamp`, nanoseconds.
    pub stamp: i64,
    /// `header.frame_id`.
    pub frame_id: String,
    /// `info.map_load_time`, nanoseconds.
    pub map_load_time: i64,
    /// `info.resolution`, metres per cell.
    pub resolution: f32,
    /// `info.width`, cells.
    pub width: u32,
    /// `info.height`, cells.
    pub height: u32,
    /// `info.origin.position`.
    pub position: [f64; 3],
    /// `info.origin.orientation` `[x, y, z, w]`.
    pub orientation: [f64; 4],
    /// Row-major from cell (0, 0), rows bottom-up: −1 unknown, 0–100 occupancy.
    pub data: Vec<i8>,
}

/// Decodes `data` in `encoding` with `read`.
fn decode<T>(
    data: &[u8],
    encoding: Encoding,
    read: impl for<'a> Fn(&mut dyn Wire<'a>) -> Result<T, WireError>,
) -> Result<T, WireError> {
    match encoding {
        Encoding::Cdr => read(&mut CdrReader::new(data)?),
        Encoding::Ros1 => read(&mut Ros1Reader::new(data)),
    }
}

fn point(w: &mut dyn Wire<'_>, field: &'static str) -> Result<[f64; 3], WireError> {
    Ok([w.f64(field)?, w.f64(field)?, w.f64(field)?])
}

fn quaternion(w: &mut dyn Wire<'_>, field: &'static str) -> Result<[f64; 4], WireError> {
    Ok([w.f64(field)?, w.f64(field)?, w.f64(field)?, w.f64(field)?])
}

impl LaserScan {
    /// Decodes a `sensor_msgs/LaserScan`.
    ///
    /// # Errors
    /// A message that ends early or holds a length past its end.
    pub fn decode(data: &[u8], encoding: Encoding) -> Result<LaserScan, WireError> {
        decode(data, encoding, |w| {
            let (stamp, frame_id) = w.header()?;
            let angle_min = w.f32("angle_min")?;
            w.f32("angle_max")?;
            let angle_increment = w.f32("angle_increment")?;
            w.f32("time_increment")?;
            w.f32("scan_time")?;
            let range_min = w.f32("range_min")?;
            let range_max = w.f32("range_max")?;
            let ranges = w.f32s("ranges")?;
            Ok(LaserScan { stamp, frame_id, angle_min, angle_increment, range_min, range_max, ranges })
        })
    }
}

impl Transform {
    /// Decodes the transforms of a `tf2_msgs/TFMessage`.
    ///
    /// # Errors
    /// A message that ends early or holds a length past its end.
    pub fn decode_all(data: &[u8], encoding: Encoding) -> Result<Vec<Transform>, WireError> {
        decode(data, encoding, |w| {
            // The smallest transform: two empty strings, a stamp and seven float64.
            let n = w.len(8 + 8 + 56, "transforms")?;
            let mut out = Vec::with_capacity(n);
            for _ in 0..n {
                let (stamp, parent) = w.header()?;
                let child = w.string("child_frame_id")?;
                let translation = point(w, "transform.translation")?;
                let rotation = quaternion(w, "transform.rotation")?;
                out.push(Transform { stamp, parent, child, translation, rotation });
            }
            Ok(out)
        })
    }
}

impl OccupancyGrid {
    /// Decodes a `nav_msgs/OccupancyGrid`.
    ///
    /// # Errors
    /// A message that ends early, holds a length past its end, or whose data is not `width × height` cells.
    pub fn decode(data: &[u8], encoding: Encoding) -> Result<OccupancyGrid, WireError> {
        decode(data, encoding, |w| {
            let (stamp, frame_id) = w.header()?;
            let map_load_time = w.time("info.map_load_time")?;
            let resolution = w.f32("info.resolution")?;
            let width = w.u32("info.width")?;
            let height = w.u32("info.height")?;
            let position = point(w, "info.origin.position")?;
            let orientation = quaternion(w, "info.origin.orientation")?;
            let n = w.len(1, "data")?;
            if n as u64 != u64::from(width) * u64::from(height) {
                return Err(WireError::Cells { width, height, count: n });
            }
            let data = w.take(n, 1, "data")?.iter().map(|&b| i8::from_ne_bytes([b])).collect();
            Ok(OccupancyGrid { stamp, frame_id, map_load_time, resolution, width, height, position, orientation, data })
        })
    }

    /// The message in CDR (ROS 2).
    pub fn encode_cdr(&self) -> Vec<u8> {
        let mut w = CdrWriter::new();
        w.time(self.stamp);
        w.string(&self.frame_id);
        w.time(self.map_load_time);
        w.f32(self.resolution);
        w.u32(self.width);
        w.u32(self.height);
        for v in self.position.iter().chain(&self.orientation) {
            w.f64(*v);
        }
        let bytes: Vec<u8> = self.data.iter().map(|v| v.to_ne_bytes()[0]).collect();
        w.bytes(&bytes);
        w.finish()
    }

    /// The yaw of the origin's orientation (rad).
    pub fn yaw(&self) -> f64 {
        super::tf::yaw(self.orientation)
    }
}

/// The ROS 2 message definition of `nav_msgs/msg/OccupancyGrid` with those it
/// uses, in the `ros2msg` schema layout rosbag2 writes into MCAP files.
pub const OCCUPANCY_GRID_SCHEMA: &str = "\
# This represents a 2-D grid map
std_msgs/Header header

# MetaData for the map
MapMetaData info

# The map data, in row-major order, starting with (0,0).
# Cell (1, 0) will be listed second, representing the next cell in the x direction.
# Cell (0, 1) will be at the index equal to info.width, followed by (1, 1).
# The values inside are application dependent, but frequently,
# 0 represents unoccupied, 1 represents definitely occupied, and
# -1 represents unknown.
int8[] data

================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id

================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec

================================================================================
MSG: nav_msgs/MapMetaData
builtin_interfaces/Time map_load_time
float32 resolution
uint32 width
uint32 height
geometry_msgs/Pose origin

================================================================================
MSG: geometry_msgs/Pose
Point position
Quaternion orientation

================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z

================================================================================
MSG: geometry_msgs/Quaternion
float64 x 0
float64 y 0
float64 z 0
float64 w 1
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_occupancy_grid_reads_back_what_was_written() {
        let grid = OccupancyGrid {
            stamp: 1_700_000_000_123_456_789,
            frame_id: "map".into(),
            map_load_time: 5,
            resolution: 0.05,
            width: 3,
            height: 2,
            position: [-1.0, 2.5, 0.0],
            orientation: [0.0, 0.0, 0.0, 1.0],
            data: vec![-1, 0, 100, 50, 0, -1],
        };
        let bytes = grid.encode_cdr();
        assert_eq!(OccupancyGrid::decode(&bytes, Encoding::Cdr), Ok(grid));
        // Cut anywhere, it is an error, never a panic.
        for cut in 0..bytes.len() {
            assert!(OccupancyGrid::decode(&bytes[..cut], Encoding::Cdr).is_err(), "cut at {cut}");
        }
    }
}
