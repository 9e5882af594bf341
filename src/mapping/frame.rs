//! Where a grid lies in the world: origin, resolution and size.

use super::carmen::Scan;
use crate::map::MapFrame;

/// The placement of a grid in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridFrame {
    /// World coordinates (m) of the bottom-left corner of cell (0, 0).
    pub origin: [f64; 2],
    /// Cell edge length (m).
    pub resolution: f64,
    pub width: u32,
    pub height: u32,
}

impl GridFrame {
    /// The smallest frame of the given resolution that covers the box [min, max].
    pub fn covering(min: [f64; 2], max: [f64; 2], resolution: f64) -> GridFrame {
        let cells = |axis: usize| (((max[axis] - min[axis]) / resolution).ceil() as u32).max(1);
        GridFrame { origin: min, resolution, width: cells(0), height: cells(1) }
    }

    /// The frame as map files keep it (no yaw: the grid is axis-aligned with the world).
    pub fn map_frame(&self) -> MapFrame {
        MapFrame { resolution: self.resolution, origin: [self.origin[0], self.origin[1], 0.0] }
    }

    /// A world point in cell units: cell (x, y) covers [x, x+1) × [y, y+1).
    pub fn to_cell_units(&self, p: [f64; 2]) -> [f64; 2] {
        [(p[0] - self.origin[0]) / self.resolution, (p[1] - self.origin[1]) / self.resolution]
    }

    /// The world coordinates of the centre of cell (x, y).
    pub fn cell_center(&self, x: u32, y: u32) -> [f64; 2] {
        [self.origin[0] + (x as f64 + 0.5) * self.resolution, self.origin[1] + (y as f64 + 0.5) * self.resolution]
    }

    /// The cell containing a world point, if it is inside the grid.
    pub fn cell_of(&self, p: [f64; 2]) -> Option<(u32, u32)> {
        let [u, v] = self.to_cell_units(p);
        let inside = u >= 0.0 && v >= 0.0 && u < self.width as f64 && v < self.height as f64;
        inside.then_some((u as u32, v as u32))
    }

    /// The frame around everything the scans observed: the poses and the hit points,
    /// leaving out the fraction `trim` of outlying hits on each side of each axis (a few
    /// beams through windows or open doors would otherwise blow up the grid), plus
    /// `margin` metres. `is_hit` says which readings are hits.
    pub fn around_scans(
        scans: &[Scan],
        resolution: f64,
        trim: f64,
        margin: f64,
        is_hit: impl Fn(f64) -> bool,
    ) -> Option<GridFrame> {
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for scan in scans {
            for (i, &r) in scan.ranges.iter().enumerate() {
                if is_hit(r) {
                    let a = scan.beam_angle(i);
                    xs.push(scan.pose.x + r * a.cos());
                    ys.push(scan.pose.y + r * a.sin());
                }
            }
        }
        let (mut min, mut max) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (axis, values) in [&mut xs, &mut ys].into_iter().enumerate() {
            values.sort_by(f64::total_cmp);
            if let (Some(lo), Some(hi)) = (trimmed(values, trim, false), trimmed(values, trim, true)) {
                min[axis] = lo;
                max[axis] = hi;
            }
        }
        for scan in scans {
            let p = [scan.pose.x, scan.pose.y];
            for axis in 0..2 {
                min[axis] = min[axis].min(p[axis]);
                max[axis] = max[axis].max(p[axis]);
            }
        }
        if !(min[0].is_finite() && min[1].is_finite() && max[0].is_finite() && max[1].is_finite()) {
            return None;
        }
        let lo = [min[0] - margin, min[1] - margin];
        let hi = [max[0] + margin, max[1] + margin];
        Some(GridFrame::covering(lo, hi, resolution))
    }
}

/// The value at quantile `trim` from the low (or high) end of sorted `values`.
fn trimmed(values: &[f64], trim: f64, high: bool) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let k = ((values.len() as f64) * trim.clamp(0.0, 0.5)).floor() as usize;
    let k = k.min(values.len() - 1);
    Some(if high { values[values.len() - 1 - k] } else { values[k] })
}
