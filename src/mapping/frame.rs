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
    /// Columns, in cells.
    pub width: u32,
    /// Rows, in cells (y up).
    pub height: u32,
}

/// A grid that would have more cells than allowed (or than a `u32` side can
/// count), found before anything is allocated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridTooLarge {
    /// The grid's sides in cells, as computed (possibly beyond `u32`, or infinite).
    pub width: f64,
    /// The height in cells, as computed (like `width`, possibly beyond `u32` or infinite).
    pub height: f64,
    /// The bound it is over.
    pub max_cells: u64,
    /// The index of the scan whose pose stretched the grid past the bound,
    /// when the hits alone would have fitted.
    pub culprit: Option<usize>,
}

/// The number of cells of `extent` metres at `resolution`, at least one (f64: it may be huge).
fn cells_along(extent: f64, resolution: f64) -> f64 {
    (extent / resolution).ceil().max(1.0)
}

/// The sides as `u32` when the grid has at most `max_cells` cells.
///
/// # Errors
/// [`GridTooLarge`] (without a culprit) when a side is NaN, infinite or above `u32::MAX`, or `width` × `height` is
/// above `max_cells`.
pub fn checked_size(width: f64, height: f64, max_cells: u64) -> Result<(u32, u32), GridTooLarge> {
    let side_ok = |s: f64| s.is_finite() && s <= u32::MAX as f64;
    if side_ok(width) && side_ok(height) && width * height <= max_cells as f64 {
        Ok((width as u32, height as u32))
    } else {
        Err(GridTooLarge { width, height, max_cells, culprit: None })
    }
}

impl GridFrame {
    /// The smallest frame of the given resolution that covers the box [min, max],
    /// if it has at most `max_cells` cells.
    ///
    /// # Errors
    /// [`GridTooLarge`] when the box at `resolution` has more than `max_cells` cells or a side beyond `u32` (see
    /// [`checked_size`]).
    pub fn covering(min: [f64; 2], max: [f64; 2], resolution: f64, max_cells: u64) -> Result<GridFrame, GridTooLarge> {
        let (width, height) = checked_size(
            cells_along(max[0] - min[0], resolution),
            cells_along(max[1] - min[1], resolution),
            max_cells,
        )?;
        Ok(GridFrame { origin: min, resolution, width, height })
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
    /// `margin` metres. `is_hit` says which readings are hits. `None` when no
    /// scan has a hit; an error when the frame would have more than `max_cells`
    /// cells (a pose far from the rest, or a tiny resolution).
    ///
    /// # Errors
    /// [`GridTooLarge`] when the frame would have more than `max_cells` cells or a side beyond `u32`; its `culprit` is
    /// the scan farthest from the median pose when the frame would fit without it.
    pub fn around_scans(
        scans: &[Scan],
        resolution: f64,
        trim: f64,
        margin: f64,
        max_cells: u64,
        is_hit: impl Fn(f64) -> bool,
    ) -> Result<Option<GridFrame>, GridTooLarge> {
        let Some((lo, hi)) = scan_bounds(scans, None, trim, margin, &is_hit) else { return Ok(None) };
        GridFrame::covering(lo, hi, resolution, max_cells).map(Some).map_err(|mut e| {
            // Blame the scan farthest from the median pose if the grid fits
            // without it (one more bounds pass, not a search: a tiny resolution
            // fails without any one scan too).
            let far = farthest_from_median(scans);
            if scans.len() > 1 {
                if let Some((lo, hi)) = scan_bounds(scans, far, trim, margin, &is_hit) {
                    if GridFrame::covering(lo, hi, resolution, max_cells).is_ok() {
                        e.culprit = far;
                    }
                }
            }
            e
        })
    }
}

/// The index of the scan whose pose is farthest (in x or y) from the median pose.
fn farthest_from_median(scans: &[Scan]) -> Option<usize> {
    let median = |coord: fn(&Scan) -> f64| {
        let mut v: Vec<f64> = scans.iter().map(coord).collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(0.0)
    };
    let (mx, my) = (median(|s| s.pose.x), median(|s| s.pose.y));
    let off = |s: &Scan| (s.pose.x - mx).abs().max((s.pose.y - my).abs());
    (0..scans.len()).max_by(|&a, &b| off(&scans[a]).total_cmp(&off(&scans[b])))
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

/// The corners (low, high) of the area the scans cover, `margin` added: the
/// hits with `trim` of them left out on each side, and every pose; the scan
/// `skip` left out. `None` when nothing finite is left.
fn scan_bounds(
    scans: &[Scan],
    skip: Option<usize>,
    trim: f64,
    margin: f64,
    is_hit: &impl Fn(f64) -> bool,
) -> Option<([f64; 2], [f64; 2])> {
    let kept = || scans.iter().enumerate().filter(move |&(i, _)| Some(i) != skip).map(|(_, s)| s);
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for scan in kept() {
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
    for scan in kept() {
        let p = [scan.pose.x, scan.pose.y];
        for axis in 0..2 {
            min[axis] = min[axis].min(p[axis]);
            max[axis] = max[axis].max(p[axis]);
        }
    }
    if !(min[0].is_finite() && min[1].is_finite() && max[0].is_finite() && max[1].is_finite()) {
        return None;
    }
    Some(([min[0] - margin, min[1] - margin], [max[0] + margin, max[1] + margin]))
}
