//! A coverage tour of a floor plan for a simulated robot: waypoints on a lattice over the
//! largest free region the robot fits in, visited greedily nearest-first along
//! breadth-first shortest paths that keep a clearance from walls.

use super::distance::distance_transform;
use super::plan::{FloorPlan, PlanPixel};
use std::collections::VecDeque;

/// Parameters of the tour, in plan pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TourOptions {
    /// Minimum distance (pixels) from the robot centre to any wall or outside pixel.
    pub clearance: f64,
    /// Lattice spacing (pixels) of the waypoints.
    pub spacing: usize,
}

/// The 8 neighbour offsets; diagonal moves need both side pixels free too.
const STEPS: [(i64, i64); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];

/// The pixels where the robot may stand: free and at least `clearance` from the rest.
pub fn safe_pixels(plan: &FloorPlan, clearance: f64) -> Vec<bool> {
    let cells = plan.cells();
    let dt = distance_transform(plan.width() as usize, plan.height() as usize, |i| cells[i] != PlanPixel::Free);
    dt.iter().zip(cells).map(|(&d, &p)| p == PlanPixel::Free && d >= clearance).collect()
}

/// The largest 8-connected region of `safe` (ties: the one with the lowest first pixel).
pub fn largest_region(width: usize, height: usize, safe: &[bool]) -> Vec<bool> {
    let mut label = vec![u32::MAX; safe.len()];
    let mut best = (0usize, u32::MAX);
    let mut next = 0u32;
    let mut queue = VecDeque::new();
    for start in 0..safe.len() {
        if !safe[start] || label[start] != u32::MAX {
            continue;
        }
        let mut size = 0;
        label[start] = next;
        queue.push_back(start);
        while let Some(i) = queue.pop_front() {
            size += 1;
            for n in neighbours(width, height, i) {
                if safe[n] && label[n] == u32::MAX {
                    label[n] = next;
                    queue.push_back(n);
                }
            }
        }
        if size > best.0 {
            best = (size, next);
        }
        next += 1;
    }
    label.iter().map(|&l| l == best.1).collect()
}

fn neighbours(width: usize, height: usize, i: usize) -> impl Iterator<Item = usize> {
    let (x, y) = ((i % width) as i64, (i / width) as i64);
    STEPS.iter().filter_map(move |&(dx, dy)| {
        let (nx, ny) = (x + dx, y + dy);
        (nx >= 0 && ny >= 0 && nx < width as i64 && ny < height as i64).then(|| ny as usize * width + nx as usize)
    })
}

/// The tour as a sequence of pixel indices (each a neighbour of the previous one), or
/// `None` when the robot fits nowhere.
pub fn coverage_tour(plan: &FloorPlan, options: &TourOptions) -> Option<Vec<usize>> {
    let (w, h) = (plan.width() as usize, plan.height() as usize);
    let region = largest_region(w, h, &safe_pixels(plan, options.clearance));
    let cells = plan.cells();
    let clearance = distance_transform(w, h, |i| cells[i] != PlanPixel::Free);
    // One waypoint per lattice block: the block's region pixel farthest from walls, so
    // that the robot drives along the middle of corridors and rooms.
    let s = options.spacing.max(1);
    let (bw, bh) = (w.div_ceil(s), h.div_ceil(s));
    let mut waypoint_of_block: Vec<Option<usize>> = vec![None; bw * bh];
    for i in (0..w * h).filter(|&i| region[i]) {
        let block = (i / w / s) * bw + (i % w) / s;
        let better = match waypoint_of_block[block] {
            None => true,
            Some(j) => clearance[i] > clearance[j],
        };
        if better {
            waypoint_of_block[block] = Some(i);
        }
    }
    let mut unvisited: Vec<bool> = waypoint_of_block.iter().map(Option::is_some).collect();
    let mut current = waypoint_of_block.iter().flatten().next().copied()?;
    let mut tour = vec![current];
    let near = (s as f64) / 2.0;
    let mark = |tour_pixel: usize, unvisited: &mut Vec<bool>| {
        let block = (tour_pixel / w / s) * bw + (tour_pixel % w) / s;
        if let Some(wp) = waypoint_of_block[block] {
            let (dx, dy) = ((wp % w) as f64 - (tour_pixel % w) as f64, (wp / w) as f64 - (tour_pixel / w) as f64);
            if dx.hypot(dy) <= near {
                unvisited[block] = false;
            }
        }
    };
    mark(current, &mut unvisited);
    let mut parent = vec![usize::MAX; w * h];
    let mut stamp = vec![0u32; w * h];
    let mut generation = 0u32;
    let mut queue = VecDeque::new();
    loop {
        // Breadth-first search to the nearest unvisited waypoint.
        generation += 1;
        queue.clear();
        queue.push_back(current);
        stamp[current] = generation;
        let mut found = None;
        while let Some(i) = queue.pop_front() {
            let block = (i / w / s) * bw + (i % w) / s;
            if unvisited[block] && waypoint_of_block[block] == Some(i) {
                found = Some(i);
                break;
            }
            for n in neighbours(w, h, i) {
                if region[n] && stamp[n] != generation && diagonal_ok(w, &region, i, n) {
                    stamp[n] = generation;
                    parent[n] = i;
                    queue.push_back(n);
                }
            }
        }
        let Some(goal) = found else {
            // Waypoints not reachable by safe diagonal moves are given up.
            return Some(tour);
        };
        let mut path = vec![goal];
        while *path.last()? != current {
            path.push(parent[*path.last()?]);
        }
        path.pop();
        for &p in path.iter().rev() {
            tour.push(p);
            mark(p, &mut unvisited);
        }
        let block = (goal / w / s) * bw + (goal % w) / s;
        unvisited[block] = false;
        current = goal;
    }
}

/// A diagonal move must not cut the corner of a pixel outside the region.
fn diagonal_ok(w: usize, region: &[bool], from: usize, to: usize) -> bool {
    let (fx, fy) = (from % w, from / w);
    let (tx, ty) = (to % w, to / w);
    fx == tx || fy == ty || (region[fy * w + tx] && region[ty * w + fx])
}
