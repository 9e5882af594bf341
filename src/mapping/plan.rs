//! Floor plans as ground truth: white is free space, darker pixels are walls, and the
//! light grey drawn around (and inside inaccessible parts of) the building is outside
//! the environment.

use super::frame::{checked_size, GridFrame, GridTooLarge};
use crate::map::{CategoricalMap, Grid, State};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};

/// What a floor-plan pixel shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanPixel {
    /// At least `free_at_least` bright: free space, e in the ground truth.
    Free,
    /// Darker than `free_at_least` and not in an outside region: o in the ground truth.
    Wall,
    /// Not part of the environment: no robot goes there, metrics skip it.
    Outside,
}

/// A floor plan: one `PlanPixel` per pixel, bottom row first (y up), like every grid.
pub type FloorPlan = Grid<PlanPixel>;

/// How plan pixels are read; see `Default`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanStyle {
    /// Pixels at least this bright are free.
    pub free_at_least: u8,
    /// The grey band of the outside (inclusive).
    pub outside_band: (u8, u8),
    /// Half-size (pixels) of a square that must fit inside a grey region for it to count
    /// as outside: wall fills of the same grey are thinner than that.
    pub outside_core: u32,
}

impl Default for PlanStyle {
    /// The IPA benchmark plans: white 255 free, anything below 250 not free, outside
    /// grey 178–205 (wall fills are darker or thinner than a 7 × 7 pixel square).
    fn default() -> PlanStyle {
        PlanStyle { free_at_least: 250, outside_band: (178, 205), outside_core: 3 }
    }
}

/// Errors of reading a floor plan.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum PlanError {
    /// The picture cannot be opened or decoded: a missing file, or a `.png` that is not a PNG.
    #[error("cannot read the floor plan `{path}`")]
    #[diagnostic(code(gridlore::mapping::plan_read))]
    Read {
        /// The plan file.
        path: PathBuf,
        /// The `image` crate's error.
        #[source]
        source: image::ImageError,
    },
    /// No pixel is bright enough to be free: e.g. an all-black picture, or one whose white is off-white (< 250).
    #[error("the floor plan `{path}` has no free (white) pixel")]
    #[diagnostic(code(gridlore::mapping::plan_no_free_space))]
    NoFreeSpace {
        /// The plan file.
        path: PathBuf,
    },
}

/// Reads a floor-plan picture (any format the `image` crate reads; colours are
/// converted to grey).
///
/// # Errors
/// [`PlanError::Read`] when the picture cannot be opened or decoded (missing file, unknown format, above the `image`
/// crate's default memory limit); [`PlanError::NoFreeSpace`] when no pixel is at least `free_at_least` bright.
pub fn load_plan(path: &Path, style: &PlanStyle) -> Result<FloorPlan, PlanError> {
    let img = image::open(path).map_err(|source| PlanError::Read { path: path.to_path_buf(), source })?.to_luma8();
    let (w, h) = img.dimensions();
    // Pictures store the top row first; grids store the bottom row first.
    let grey: Vec<u8> =
        (0..h).flat_map(|y| (0..w).map(move |x| (x, h - 1 - y))).map(|(x, y)| img.get_pixel(x, y).0[0]).collect();
    let plan = classify(w, h, &grey, style);
    if !plan.cells().contains(&PlanPixel::Free) {
        return Err(PlanError::NoFreeSpace { path: path.to_path_buf() });
    }
    Ok(plan)
}

/// Classifies grey values (bottom row first). Grey pixels of the outside band count as
/// outside when their 4-connected region of band pixels contains a core square of
/// `2·outside_core + 1` pixels; thinner band regions are wall fill.
pub fn classify(width: u32, height: u32, grey: &[u8], style: &PlanStyle) -> FloorPlan {
    let (w, h) = (width as usize, height as usize);
    let (lo, hi) = style.outside_band;
    let band: Vec<bool> = grey.iter().map(|&v| v >= lo && v <= hi).collect();
    let core = cores(w, h, &band, style.outside_core as usize);
    // Flood the band regions from their core pixels.
    let mut outside = vec![false; w * h];
    let mut queue: VecDeque<usize> = (0..w * h).filter(|&i| core[i]).collect();
    for &i in &queue {
        outside[i] = true;
    }
    while let Some(i) = queue.pop_front() {
        let (x, y) = (i % w, i / w);
        let neighbours =
            [(x > 0).then(|| i - 1), (x + 1 < w).then(|| i + 1), (y > 0).then(|| i - w), (y + 1 < h).then(|| i + w)];
        for n in neighbours.into_iter().flatten() {
            if band[n] && !outside[n] {
                outside[n] = true;
                queue.push_back(n);
            }
        }
    }
    let cells = grey
        .iter()
        .zip(&outside)
        .map(|(&v, &out)| {
            if v >= style.free_at_least {
                PlanPixel::Free
            } else if out {
                PlanPixel::Outside
            } else {
                PlanPixel::Wall
            }
        })
        .collect();
    Grid::from_cells(width, height, cells).unwrap_or_else(|| Grid::filled(width, height, PlanPixel::Outside))
}

/// The pixels whose (2r+1)² square lies inside the grid and entirely in `mask`
/// (summed-area table).
fn cores(w: usize, h: usize, mask: &[bool], r: usize) -> Vec<bool> {
    let mut sum = vec![0u32; (w + 1) * (h + 1)];
    for y in 0..h {
        for x in 0..w {
            sum[(y + 1) * (w + 1) + x + 1] =
                u32::from(mask[y * w + x]) + sum[y * (w + 1) + x + 1] + sum[(y + 1) * (w + 1) + x]
                    - sum[y * (w + 1) + x];
        }
    }
    let side = 2 * r + 1;
    let full = (side * side) as u32;
    let mut core = vec![false; w * h];
    for y in r..h.saturating_sub(r) {
        for x in r..w.saturating_sub(r) {
            let (x0, y0, x1, y1) = (x - r, y - r, x + r + 1, y + r + 1);
            let s = sum[y1 * (w + 1) + x1] + sum[y0 * (w + 1) + x0] - sum[y0 * (w + 1) + x1] - sum[y1 * (w + 1) + x0];
            core[y * w + x] = s == full;
        }
    }
    core
}

/// The state a plan pixel has in a ground-truth map.
pub fn truth_state(p: PlanPixel) -> State {
    match p {
        PlanPixel::Free => State::Empty,
        PlanPixel::Wall => State::Occupied,
        PlanPixel::Outside => State::Unknown,
    }
}

/// The ground truth of `plan` (pixels of `plan_resolution` m, origin at its bottom-left
/// corner) in `frame`: a cell is occupied if any plan pixel centred in it is a wall,
/// else empty if its free pixels are at least as many as its outside ones, else
/// unknown (not part of the environment). A cell that holds no pixel centre takes the
/// pixel under its own centre; cells off the plan are unknown.
pub fn truth_map(plan: &FloorPlan, plan_resolution: f64, frame: &GridFrame) -> CategoricalMap {
    let mut counts = vec![[0u32; 3]; frame.width as usize * frame.height as usize];
    for c in plan.positions() {
        let centre = [(c.x as f64 + 0.5) * plan_resolution, (c.y as f64 + 0.5) * plan_resolution];
        if let Some((x, y)) = frame.cell_of(centre) {
            let k = match plan.get(c) {
                PlanPixel::Wall => 0,
                PlanPixel::Free => 1,
                PlanPixel::Outside => 2,
            };
            counts[y as usize * frame.width as usize + x as usize][k] += 1;
        }
    }
    let mut map = Grid::filled(frame.width, frame.height, State::Unknown);
    for (i, [wall, free, outside]) in counts.into_iter().enumerate() {
        let cell = map.cell_at(i);
        let state = if wall > 0 {
            State::Occupied
        } else if free > 0 && free >= outside {
            State::Empty
        } else if outside > 0 {
            State::Unknown
        } else {
            let [px, py] = frame.cell_center(cell.x, cell.y);
            let (u, v) = (px / plan_resolution, py / plan_resolution);
            plan.at(u.floor() as i64, v.floor() as i64).map_or(State::Unknown, |p| truth_state(*p))
        };
        *map.get_mut(cell) = state;
    }
    map
}

/// The frame of a plan at `resolution`: origin at the plan's bottom-left corner.
/// An error when it would have more than `max_cells` cells.
///
/// # Errors
/// [`GridTooLarge`] when the plan at `resolution` needs more than `max_cells` cells or a side beyond `u32`.
pub fn plan_frame(
    plan: &FloorPlan,
    plan_resolution: f64,
    resolution: f64,
    max_cells: u64,
) -> Result<GridFrame, GridTooLarge> {
    let size = [plan.width() as f64 * plan_resolution, plan.height() as f64 * plan_resolution];
    // Round so that equal resolutions give exactly the plan's size.
    let cells = |s: f64| (s / resolution - 1e-9).ceil().max(1.0);
    let (width, height) = checked_size(cells(size[0]), cells(size[1]), max_cells)?;
    Ok(GridFrame { origin: [0.0, 0.0], resolution, width, height })
}
