//! Scans from a bag: each `sensor_msgs/LaserScan` with the pose of its
//! laser frame in the map frame, looked up in the bag's TF tree at the scan's
//! stamp, as the scans of a CARMEN log carry theirs. A scan whose transform
//! is not known at its stamp is skipped and counted.

use super::carmen::{Pose, Scan};
use crate::format::bag::messages::{LaserScan, Transform};
use crate::format::bag::tf::TfTree;
use crate::format::bag::{self, BagError, Topic};
use std::f64::consts::PI;
use std::path::Path;

/// Which topics and frames to read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScanTopics {
    /// The `sensor_msgs/LaserScan` topic (`/scan`).
    pub scan: String,
    /// The stamped transforms (`/tf`).
    pub tf: String,
    /// The static transforms (`/tf_static`).
    pub tf_static: String,
    /// The frame the map is made in (`map`).
    pub frame: String,
}

impl Default for ScanTopics {
    fn default() -> ScanTopics {
        ScanTopics { scan: "/scan".into(), tf: "/tf".into(), tf_static: "/tf_static".into(), frame: "map".into() }
    }
}

/// The scans of a bag that have a pose, and what was left out.
#[derive(Clone, Debug, Default)]
pub struct BagScans {
    /// In bag order; `line` is the message's number on the scan topic (from 1).
    pub scans: Vec<Scan>,
    /// LaserScan messages read.
    pub messages: usize,
    /// Of those, how many had no transform to the map frame at their stamp.
    pub skipped: usize,
    /// The first skipped scan's number and why.
    pub first_skip: Option<(usize, String)>,
    /// Transforms left out (a zero or non-finite rotation or translation).
    pub bad_transforms: usize,
}

/// A range reading as the sensor model reads it: LaserScan's float32 widened
/// to the shortest decimal that rounds to it (drivers measure in decimal
/// units, and the widening keeps a log's `1.23` exactly `1.23`); `+inf` and
/// readings beyond `range_max` are no return (REP 117), others outside the
/// valid interval (NaN, `−inf`, below `range_min`) are dropped (NaN).
pub fn widen_range(r: f32, range_min: f32, range_max: f32) -> f64 {
    if r.is_nan() || r < range_min {
        f64::NAN
    } else if r > range_max || r == f32::INFINITY {
        f64::MAX
    } else {
        // Rust prints the shortest decimal that reads back as the same f32.
        r.to_string().parse().unwrap_or(f64::from(r))
    }
}

/// An angle widened from float32: the fraction π·k/q (q ≤ 4096, smallest q
/// first) that rounds to it, as scanners lay out their beams (181 beams over π,
/// 0.25° steps), or else its own value; either way within half a float32 step.
pub fn widen_angle(a: f32) -> f64 {
    let wide = f64::from(a);
    if !wide.is_finite() {
        return wide;
    }
    for q in 1..=4096u32 {
        let k = (wide * f64::from(q) / PI).round();
        let exact = PI * k / f64::from(q);
        if exact as f32 == a {
            return exact;
        }
    }
    wide
}

/// Reads the scans of the bag at `path` with their poses in `topics.frame`.
///
/// # Errors
/// The bag's [`BagError`]s; [`BagError::NoTopic`] or [`BagError::WrongType`] for a scan topic that is missing or
/// not `sensor_msgs/LaserScan`; [`BagError::Message`] for a message of the three topics that does not decode.
pub fn read_bag_scans(path: &Path, topics: &ScanTopics) -> Result<BagScans, BagError> {
    let mut tree = TfTree::default();
    let mut raw: Vec<LaserScan> = Vec::new();
    let want = |t: &Topic| {
        (t.name == topics.scan && t.is("sensor_msgs", "LaserScan"))
            || ((t.name == topics.tf || t.name == topics.tf_static)
                && (t.is("tf2_msgs", "TFMessage") || t.is("tf", "tfMessage")))
    };
    let found = bag::read(path, &want, &mut |topic, message| {
        let Some(encoding) = topic.encoding else { return Ok(()) };
        let fail = |reason| BagError::Message {
            path: path.to_path_buf(),
            topic: topic.name.clone(),
            type_name: topic.type_name.clone(),
            index: topic.count,
            at: message.at,
            reason: Box::new(reason),
        };
        if topic.name == topics.scan {
            raw.push(LaserScan::decode(message.data, encoding).map_err(fail)?);
        } else {
            let fixed = topic.name == topics.tf_static;
            for t in Transform::decode_all(message.data, encoding).map_err(fail)? {
                tree.insert(&t, fixed);
            }
        }
        Ok(())
    })?;
    bag::find_topic(path, &found, &topics.scan, "sensor_msgs", "LaserScan")?;
    tree.seal();
    let mut out = BagScans { messages: raw.len(), bad_transforms: tree.rejected, ..BagScans::default() };
    let mut layout: Option<((u32, u32), (f64, f64))> = None;
    for (i, s) in raw.iter().enumerate() {
        let pose = match tree.lookup(&topics.frame, &s.frame_id, s.stamp) {
            Ok(p) => p,
            Err(e) => {
                out.skipped += 1;
                out.first_skip.get_or_insert((i + 1, e.to_string()));
                continue;
            }
        };
        let key = (s.angle_min.to_bits(), s.angle_increment.to_bits());
        let (start_angle, angle_step) = match layout {
            Some((k, angles)) if k == key => angles,
            _ => {
                let angles = (widen_angle(s.angle_min), widen_angle(s.angle_increment));
                layout = Some((key, angles));
                angles
            }
        };
        out.scans.push(Scan {
            pose: Pose { x: pose.translation[0], y: pose.translation[1], theta: pose.yaw() },
            start_angle,
            angle_step,
            ranges: s.ranges.iter().map(|&r| widen_range(r, s.range_min, s.range_max)).collect(),
            timestamp: s.stamp as f64 / 1e9,
            line: i + 1,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float32_readings_widen_to_the_values_a_log_holds() {
        assert_eq!(widen_range(1.23, 0.0, 100.0), 1.23);
        assert_eq!(widen_range(81.83, 0.0, 100.0), 81.83);
        assert_eq!(widen_range(f32::INFINITY, 0.0, 100.0), f64::MAX);
        assert_eq!(widen_range(120.0, 0.0, 100.0), f64::MAX);
        assert!(widen_range(0.01, 0.02, 100.0).is_nan());
        assert!(widen_range(f32::NAN, 0.0, 100.0).is_nan());
        assert_eq!(widen_angle((PI / 180.0) as f32), PI / 180.0);
        assert_eq!(widen_angle((-PI / 2.0) as f32), -PI / 2.0);
        assert_eq!(widen_angle((PI / 360.0) as f32), PI / 360.0);
        assert_eq!(widen_angle(0.0), 0.0);
        // Not a fraction of π that rounds to it: its own value.
        let odd = 0.123_456_79_f32;
        assert_eq!(widen_angle(odd) as f32, odd);
    }
}
