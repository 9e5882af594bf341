//! `nav_msgs/OccupancyGrid` messages as gridlore maps and back, in ROS map
//! semantics: −1 unknown, 0 free, 100 occupied, and the grades 1–99 of
//! map_server's `scale` mode kept as masses as a graded YAML map keeps them
//! (SEMANTICS §2.5); any other value is unknown, as nav2 reads a raw value above 100.

use super::messages::OccupancyGrid;
use super::{find_topic, BagError, Topic};
use crate::format::ros::{Ambiguous, Reading};
use crate::format::AnyMap;
use crate::map::{CategoricalMap, Grid, MapFrame, State};
use std::path::Path;

/// One OccupancyGrid message of a bag.
#[derive(Clone, Debug, PartialEq)]
pub struct GridMessage {
    /// Its log time (ns).
    pub log_time: i64,
    /// Its number on the topic, from 1.
    pub index: u64,
    /// The message.
    pub grid: OccupancyGrid,
}

/// Reads every OccupancyGrid message on `topic`, in bag order, and the bag's topics.
///
/// # Errors
/// The bag's [`BagError`]s; [`BagError::NoTopic`] or [`BagError::WrongType`] for a topic that is missing or not
/// `nav_msgs/OccupancyGrid`; [`BagError::Message`] for a message that does not decode.
pub fn read_grids(path: &Path, topic: &str) -> Result<(Vec<GridMessage>, Vec<Topic>), BagError> {
    let mut grids = Vec::new();
    let want = |t: &Topic| t.name == topic && t.is("nav_msgs", "OccupancyGrid");
    let topics = super::read(path, &want, &mut |t, m| {
        let Some(encoding) = t.encoding else { return Ok(()) };
        let grid = OccupancyGrid::decode(m.data, encoding).map_err(|reason| BagError::Message {
            path: path.to_path_buf(),
            topic: t.name.clone(),
            type_name: t.type_name.clone(),
            index: t.count,
            at: m.at,
            reason: Box::new(reason),
        })?;
        grids.push(GridMessage { log_time: m.time, index: t.count, grid });
        Ok(())
    })?;
    find_topic(path, &topics, topic, "nav_msgs", "OccupancyGrid")?;
    Ok((grids, topics))
}

/// A cell value as map_server's reading of it.
pub fn reading(value: i8) -> Reading {
    match value {
        0 => Reading::Free,
        100 => Reading::Occupied,
        1..=99 => Reading::Graded(value as u8),
        _ => Reading::Unknown,
    }
}

/// A float32 widened to the shortest decimal that rounds to it (a map's `0.05` stays 0.05).
fn widen(v: f32) -> f64 {
    v.to_string().parse().unwrap_or(f64::from(v))
}

impl OccupancyGrid {
    /// The map: categorical, or a mass map when a cell is graded (as a graded YAML map reads).
    pub fn to_map(&self, ambiguous: Ambiguous) -> Option<AnyMap> {
        let readings: Vec<Reading> = self.data.iter().map(|&v| reading(v)).collect();
        Some(if readings.iter().any(|r| matches!(r, Reading::Graded(_))) {
            AnyMap::Mass(Grid::from_cells(
                self.width,
                self.height,
                readings.iter().map(|r| r.mass(ambiguous)).collect(),
            )?)
        } else {
            AnyMap::Categorical(Grid::from_cells(
                self.width,
                self.height,
                readings.iter().map(|r| r.state(ambiguous)).collect(),
            )?)
        })
    }

    /// The map's frame: its resolution, and the origin's position and yaw.
    pub fn frame(&self) -> MapFrame {
        MapFrame { resolution: widen(self.resolution), origin: [self.position[0], self.position[1], self.yaw()] }
    }

    /// Whether `other` lays its cells where this one does (size, resolution, origin): a live session can go on.
    pub fn same_geometry(&self, other: &OccupancyGrid) -> bool {
        (self.width, self.height, self.resolution.to_bits()) == (other.width, other.height, other.resolution.to_bits())
            && self.position == other.position
            && self.orientation == other.orientation
    }

    /// This message with `map`'s cells as its data (−1 / 0 / 100), header and info kept; conflicts,
    /// which ROS maps cannot hold, become −1 and are counted.
    pub fn with_cells(&self, map: &CategoricalMap) -> (OccupancyGrid, usize) {
        let mut conflicts = 0;
        let data = map
            .cells()
            .iter()
            .map(|s| match s {
                State::Empty => 0,
                State::Occupied => 100,
                State::Unknown => -1,
                State::Conflict => {
                    conflicts += 1;
                    -1
                }
            })
            .collect();
        (OccupancyGrid { data, ..self.clone() }, conflicts)
    }
}

/// The messages `solve --at`/`--every` pick: with `at` (seconds) the last one stamped at or before
/// it (none if all are later); with `every` N the 1st, N+1st, ... and the last; else all.
pub fn select(grids: &[GridMessage], at: Option<f64>, every: Option<usize>) -> Vec<&GridMessage> {
    if let Some(at) = at {
        let limit = (at * 1e9).floor();
        return grids.iter().rev().find(|g| (g.grid.stamp as f64) <= limit).into_iter().collect();
    }
    let every = every.unwrap_or(1).max(1);
    let last = grids.len().saturating_sub(1);
    grids.iter().enumerate().filter(|(i, _)| i % every == 0 || *i == last).map(|(_, g)| g).collect()
}
