//! Building evidential grid maps: from CARMEN laser logs with known poses, from a
//! simulated robot in a floor plan, and the ground truth derived from floor plans.

pub mod align;
pub mod bag_scans;
pub mod carmen;
pub mod distance;
pub mod frame;
pub mod grid_mapping;
pub mod log_map;
pub mod plan;
pub mod raycast;
pub mod sensor;
pub mod simulate;
pub mod thin;
pub mod tour;

pub use carmen::{read_log, Pose, Scan};
pub use frame::{GridFrame, GridTooLarge};
pub use grid_mapping::{build_mass_map, FusionOptions, BYTES_PER_CELL};
pub use log_map::{map_log, LogGrid, MapLogError};
pub use sensor::SensorModel;
pub use thin::Thinning;
