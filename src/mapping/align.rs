//! Estimated ground truth for a real map: a floor plan is aligned to the map by a
//! similarity transform (scale, rotation, optional mirror, translation) found
//! coarse-to-fine by minimising a symmetric truncated chamfer distance between the plan's
//! walls and the map's occupied cells; the plan is then drawn in the map's frame.

use super::distance::distance_transform;
use super::plan::{truth_state, FloorPlan, PlanPixel};
use crate::map::{CategoricalMap, Grid, State};
use rayon::prelude::*;

/// Plan pixel (u, v) (pixel units, y up) → map cell units:
/// p = R(rotation) · scale · (mirror ? (−u, v) : (u, v)) + translation.
///
/// Written out rather than taken from nalgebra: its `Similarity2` has no mirror
/// (a general `Affine2` and its inverse would be needed), and the crate would be
/// the largest in the build for these two functions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity {
    /// Map cells per plan pixel.
    pub scale: f64,
    /// Radians, counter-clockwise.
    pub rotation: f64,
    /// Whether the plan is mirrored (u → −u) before scaling and rotation.
    pub mirror: bool,
    /// Added last, in map cells: where the plan's origin lands.
    pub translation: [f64; 2],
}

impl Similarity {
    /// Plan pixel coordinates → map cell coordinates (cell (x, y) covers [x, x+1) × [y, y+1)).
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let u = if self.mirror { -p[0] } else { p[0] };
        let (s, c) = self.rotation.sin_cos();
        let (x, y) = (self.scale * u, self.scale * p[1]);
        [c * x - s * y + self.translation[0], s * x + c * y + self.translation[1]]
    }

    /// The inverse of [`apply`](Self::apply): map cell coordinates → plan pixel coordinates.
    pub fn invert(&self, q: [f64; 2]) -> [f64; 2] {
        let (x, y) = (q[0] - self.translation[0], q[1] - self.translation[1]);
        let (s, c) = self.rotation.sin_cos();
        let (u, v) = ((c * x + s * y) / self.scale, (-s * x + c * y) / self.scale);
        [if self.mirror { -u } else { u }, v]
    }
}

/// Parameters of the search; see `Default`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignOptions {
    /// Distances (map cells) are truncated here, so clutter and unseen walls cost a bounded amount.
    pub truncation: f64,
    /// At most this many wall points of each side enter the score.
    pub max_points: usize,
    /// Also try mirrored plans.
    pub allow_mirror: bool,
    /// Coarse rotation step (radians).
    pub rotation_step: f64,
    /// Coarse scales relative to the estimate from the spread of the walls.
    pub scale_range: (f64, f64),
}

impl Default for AlignOptions {
    /// Truncation 10 cells (0.5 m at 5 cm: the pose error and wall thickness of a real
    /// map stay well inside), 4000 points, 5° coarse rotations, scales 0.7–1.4 × the
    /// estimate (clutter and unseen walls bias the spread of the walls by far less).
    fn default() -> AlignOptions {
        AlignOptions {
            truncation: 10.0,
            max_points: 4000,
            allow_mirror: true,
            rotation_step: 5f64.to_radians(),
            scale_range: (0.7, 1.4),
        }
    }
}

/// The result of an alignment.
#[derive(Clone, Debug)]
pub struct Alignment {
    /// The best transform found: plan pixels → map cells.
    pub transform: Similarity,
    /// The plan drawn in the map's frame: walls o, free e, outside and off-plan Θ.
    pub truth: CategoricalMap,
    /// Fraction of the map's fixed cells (e or o) whose state the truth matches.
    pub agreement: f64,
    /// The chamfer cost of the transform (mean truncated distance, map cells).
    pub cost: f64,
}

struct Scorer<'a> {
    plan: &'a FloorPlan,
    map_dt: Vec<f64>,
    plan_dt: Vec<f64>,
    plan_walls: Vec<[f64; 2]>,
    map_walls: Vec<[f64; 2]>,
    map_size: (usize, usize),
    truncation: f64,
}

impl Scorer<'_> {
    fn cost(&self, t: &Similarity) -> f64 {
        let tau = self.truncation;
        let (w, h) = self.map_size;
        let forward: f64 = self
            .plan_walls
            .iter()
            .map(|&p| {
                let [x, y] = t.apply(p);
                lookup(&self.map_dt, w, h, x, y).map_or(tau, |d| d.min(tau))
            })
            .sum::<f64>()
            / self.plan_walls.len().max(1) as f64;
        let (pw, ph) = (self.plan.width() as usize, self.plan.height() as usize);
        let backward: f64 = self
            .map_walls
            .iter()
            .map(|&q| {
                let [u, v] = t.invert(q);
                lookup(&self.plan_dt, pw, ph, u, v).map_or(tau, |d| (d * t.scale).min(tau))
            })
            .sum::<f64>()
            / self.map_walls.len().max(1) as f64;
        forward + backward
    }
}

fn lookup(d: &[f64], w: usize, h: usize, x: f64, y: f64) -> Option<f64> {
    (x >= 0.0 && y >= 0.0 && x < w as f64 && y < h as f64).then(|| d[y as usize * w + x as usize])
}

/// Every k-th point so that at most `max` remain (deterministic).
fn thin(points: Vec<[f64; 2]>, max: usize) -> Vec<[f64; 2]> {
    let k = points.len().div_ceil(max.max(1)).max(1);
    points.into_iter().step_by(k).collect()
}

fn centroid_and_spread(points: &[[f64; 2]]) -> ([f64; 2], f64) {
    let n = points.len().max(1) as f64;
    let c = [points.iter().map(|p| p[0]).sum::<f64>() / n, points.iter().map(|p| p[1]).sum::<f64>() / n];
    let var = points.iter().map(|p| (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sum::<f64>() / n;
    (c, var.sqrt())
}

/// Nothing to align: a plan or a map without a single wall cell (`align` of an all-white plan).
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("nothing to align: the plan or the map has no wall")]
#[diagnostic(
    code(gridlore::mapping::no_walls),
    help("the plan needs dark wall pixels and the map occupied cells; check that the right files are given")
)]
pub struct NoWalls;

/// Aligns `plan` to `map`; `None` when either has no walls (the error for it: [`NoWalls`]).
pub fn align_plan(plan: &FloorPlan, map: &CategoricalMap, options: &AlignOptions) -> Option<Alignment> {
    let (mw, mh) = (map.width() as usize, map.height() as usize);
    let (pw, ph) = (plan.width() as usize, plan.height() as usize);
    let map_cells = map.cells();
    let plan_cells = plan.cells();
    let centre = |i: usize, w: usize| [(i % w) as f64 + 0.5, (i / w) as f64 + 0.5];
    let all_map_walls: Vec<[f64; 2]> =
        (0..mw * mh).filter(|&i| map_cells[i] == State::Occupied).map(|i| centre(i, mw)).collect();
    let all_plan_walls: Vec<[f64; 2]> =
        (0..pw * ph).filter(|&i| plan_cells[i] == PlanPixel::Wall).map(|i| centre(i, pw)).collect();
    if all_map_walls.is_empty() || all_plan_walls.is_empty() {
        return None;
    }
    let (map_c, map_r) = centroid_and_spread(&all_map_walls);
    let (plan_c, plan_r) = centroid_and_spread(&all_plan_walls);
    let scorer = Scorer {
        plan,
        map_dt: distance_transform(mw, mh, |i| map_cells[i] == State::Occupied),
        plan_dt: distance_transform(pw, ph, |i| plan_cells[i] == PlanPixel::Wall),
        plan_walls: thin(all_plan_walls, options.max_points),
        map_walls: thin(all_map_walls, options.max_points),
        map_size: (mw, mh),
        truncation: options.truncation,
    };
    // Coarse: rotations × scales × mirror, translation putting the centroids together.
    let s0 = map_r / plan_r;
    let mut coarse = Vec::new();
    let rotations = (std::f64::consts::TAU / options.rotation_step).round().max(1.0) as usize;
    let (lo, hi) = options.scale_range;
    let scales = 15;
    for mirror in [false, true] {
        if mirror && !options.allow_mirror {
            continue;
        }
        for r in 0..rotations {
            for k in 0..scales {
                let scale = s0 * lo * (hi / lo).powf(k as f64 / (scales - 1) as f64);
                let mut t =
                    Similarity { scale, rotation: r as f64 * options.rotation_step, mirror, translation: [0.0; 2] };
                let moved = t.apply(plan_c);
                t.translation = [map_c[0] - moved[0], map_c[1] - moved[1]];
                coarse.push(t);
            }
        }
    }
    let mut scored: Vec<(f64, Similarity)> = coarse.par_iter().map(|t| (scorer.cost(t), *t)).collect();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    scored.truncate(12);
    // Fine: pattern search from the best coarse candidates.
    let refined: Vec<(f64, Similarity)> =
        scored.par_iter().map(|&(_, t)| refine(&scorer, t, options.rotation_step)).collect();
    let best = refined.into_iter().min_by(|a, b| a.0.total_cmp(&b.0))?;
    let truth = plan_in_map(plan, map.width(), map.height(), &best.1);
    Some(Alignment { transform: best.1, agreement: agreement(map, &truth), truth, cost: best.0 })
}

/// Coordinate-wise pattern search with halving steps.
fn refine(scorer: &Scorer, start: Similarity, rotation_step: f64) -> (f64, Similarity) {
    let mut t = start;
    let mut cost = scorer.cost(&t);
    let (mut dr, mut ds, mut dt) = (rotation_step / 2.0, 0.05, scorer.truncation * 1.5);
    while dt > 0.02 {
        let mut improved = true;
        while improved {
            improved = false;
            let candidates = [
                Similarity { rotation: t.rotation + dr, ..t },
                Similarity { rotation: t.rotation - dr, ..t },
                Similarity { scale: t.scale * (1.0 + ds), ..t },
                Similarity { scale: t.scale / (1.0 + ds), ..t },
                Similarity { translation: [t.translation[0] + dt, t.translation[1]], ..t },
                Similarity { translation: [t.translation[0] - dt, t.translation[1]], ..t },
                Similarity { translation: [t.translation[0], t.translation[1] + dt], ..t },
                Similarity { translation: [t.translation[0], t.translation[1] - dt], ..t },
            ];
            for c in candidates {
                // Scale and rotate about the map centroid of the plan, not the origin.
                let c = keep_centre(&t, c, scorer);
                let k = scorer.cost(&c);
                if k < cost {
                    cost = k;
                    t = c;
                    improved = true;
                }
            }
        }
        dr /= 2.0;
        ds /= 2.0;
        dt /= 2.0;
    }
    (cost, t)
}

/// Adjusts the translation of `c` so that the plan's centre stays where `t` put it when
/// only scale or rotation changed (keeps the search coordinates independent).
fn keep_centre(t: &Similarity, c: Similarity, scorer: &Scorer) -> Similarity {
    if c.translation != t.translation {
        return c;
    }
    let centre = [scorer.plan.width() as f64 / 2.0, scorer.plan.height() as f64 / 2.0];
    let (a, b) = (t.apply(centre), c.apply(centre));
    Similarity { translation: [c.translation[0] + a[0] - b[0], c.translation[1] + a[1] - b[1]], ..c }
}

/// The plan drawn into a `width` × `height` map: each cell samples the plan at 3 × 3
/// points; any wall makes it occupied, else the majority of free against
/// outside/off-plan samples decides between e and Θ.
pub fn plan_in_map(plan: &FloorPlan, width: u32, height: u32, t: &Similarity) -> CategoricalMap {
    let cells: Vec<State> = (0..width as usize * height as usize)
        .into_par_iter()
        .map(|i| {
            let (x, y) = ((i % width as usize) as f64, (i / width as usize) as f64);
            let (mut free, mut other) = (0, 0);
            for a in [1.0 / 6.0, 0.5, 5.0 / 6.0] {
                for b in [1.0 / 6.0, 0.5, 5.0 / 6.0] {
                    let [u, v] = t.invert([x + a, y + b]);
                    match plan.at(u.floor() as i64, v.floor() as i64) {
                        Some(PlanPixel::Wall) => return State::Occupied,
                        Some(PlanPixel::Free) => free += 1,
                        _ => other += 1,
                    }
                }
            }
            if free > other {
                truth_state(PlanPixel::Free)
            } else {
                State::Unknown
            }
        })
        .collect();
    Grid::from_cells(width, height, cells).unwrap_or_else(|| Grid::filled(width, height, State::Unknown))
}

/// Fraction of the map's fixed cells (e or o) whose state `truth` has too.
pub fn agreement(map: &CategoricalMap, truth: &CategoricalMap) -> f64 {
    let (mut fixed, mut same) = (0usize, 0usize);
    for (m, t) in map.cells().iter().zip(truth.cells()) {
        if m.is_fixed() {
            fixed += 1;
            same += usize::from(m == t);
        }
    }
    same as f64 / fixed.max(1) as f64
}
