//! Derived masses for viewers: a `foxglove_msgs/msg/Grid` (Foxglove's Grid,
//! in its ROS 2 form, CDR) beside the OccupancyGrid, five float32 layers a
//! cell: the belief and plausibility of occupied and of empty, and the
//! conflict mass, so a user sees in Foxglove's 3D panel what the rules left uncertain.

use super::cdr::CdrWriter;
use super::messages::OccupancyGrid;
use crate::map::{MassMap, State};

/// The layers, in cell order.
pub const LAYERS: [&str; 5] =
    ["occupied_belief", "occupied_plausibility", "empty_belief", "empty_plausibility", "conflict"];

/// `PackedElementField.FLOAT32`.
const FLOAT32: u8 = 7;

/// The five layers of one cell: bel(o) = m(o), pl(o) = m(o) + m(Θ), the same for e, and m(∅).
pub fn layers(m: &crate::map::Mass) -> [f32; 5] {
    let (o, e, u, c) = (m.get(State::Occupied), m.get(State::Empty), m.get(State::Unknown), m.get(State::Conflict));
    [o as f32, (o + u) as f32, e as f32, (e + u) as f32, c as f32]
}

/// The Grid of `masses` laid where `like` lies (its stamp, frame, origin and resolution), in CDR.
pub fn grid_cdr(like: &OccupancyGrid, masses: &MassMap) -> Vec<u8> {
    let mut w = CdrWriter::new();
    w.time(like.stamp);
    w.string(&like.frame_id);
    for v in like.position.iter().chain(&like.orientation) {
        w.f64(*v);
    }
    w.u32(masses.width());
    let cell = like.frame().resolution;
    w.f64(cell);
    w.f64(cell);
    let stride = 4 * LAYERS.len() as u32;
    w.u32(stride * masses.width());
    w.u32(stride);
    w.u32(LAYERS.len() as u32);
    for (k, name) in LAYERS.iter().enumerate() {
        w.string(name);
        w.u32(4 * k as u32);
        w.u8(FLOAT32);
    }
    // Rows from the origin along +y: the grid's own order (bottom row first).
    let data: Vec<u8> = masses.cells().iter().flat_map(layers).flat_map(f32::to_le_bytes).collect();
    w.bytes(&data);
    w.finish()
}

/// The ROS 2 definition of `foxglove_msgs/msg/Grid` and the messages it uses, as rosbag2 writes schemas.
pub const GRID_SCHEMA: &str = "\
# A 2D grid of data
builtin_interfaces/Time timestamp
string frame_id
geometry_msgs/Pose pose
uint32 column_count
foxglove_msgs/Vector2 cell_size
uint32 row_stride
uint32 cell_stride
foxglove_msgs/PackedElementField[] fields
uint8[] data

================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec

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

================================================================================
MSG: foxglove_msgs/Vector2
float64 x
float64 y

================================================================================
MSG: foxglove_msgs/PackedElementField
uint8 UNKNOWN=0
uint8 UINT8=1
uint8 INT8=2
uint8 UINT16=3
uint8 INT16=4
uint8 UINT32=5
uint8 INT32=6
uint8 FLOAT32=7
uint8 FLOAT64=8
string name
uint32 offset
uint8 type
";
