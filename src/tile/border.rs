//! The second pass: the components that cross tile borders, each solved once
//! over a window of its own.
//!
//! The pieces the tiles hand on are parts of whole components. Pieces that
//! share a cell belong to one component and are gathered into a **cluster**;
//! a cluster's window grounds every op within reach of its cells, and a
//! component found there that has a cell outside the cluster is not yet whole:
//! its cells join the cluster and the window is ground again. Two clusters can
//! grow into one component (joined through a tile that found it whole but
//! did not own it); the component is then counted once, by its first cell.

use super::components::{Lowered, Patch, Settings};
use super::first::indices;
use super::plan::Plan;
use super::tally::Tally;
use super::TileError;
use crate::cnf::Levels;
use crate::ground::part::{ground_part, Within};
use crate::ir::Program;
use crate::map::{MapSource, Rect};
use rustc_hash::FxHashMap;

/// One component solved by the second pass.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct BorderComponent {
    /// Its first cell (linear index in the map).
    pub first: u64,
    /// Its figures.
    pub tally: Tally,
    /// Its cell variables whose value is not the fused state's.
    pub patches: Vec<Patch>,
}

/// The pieces gathered by shared cells: each cluster's cells (linear indices,
/// ascending), clusters in the order of their first cell.
pub fn clusters<'a>(pieces: impl IntoIterator<Item = &'a Vec<u64>>) -> Vec<Vec<u64>> {
    let pieces: Vec<&Vec<u64>> = pieces.into_iter().collect();
    let mut parent: Vec<usize> = (0..pieces.len()).collect();
    fn find(parent: &mut [usize], mut a: usize) -> usize {
        while parent[a] != a {
            parent[a] = parent[parent[a]];
            a = parent[a];
        }
        a
    }
    let mut owner: FxHashMap<u64, usize> = FxHashMap::default();
    for (p, cells) in pieces.iter().enumerate() {
        for &c in cells.iter() {
            if let Some(&q) = owner.get(&c) {
                let (a, b) = (find(&mut parent, p), find(&mut parent, q));
                parent[a.max(b)] = a.min(b);
            } else {
                owner.insert(c, p);
            }
        }
    }
    let mut by_root: FxHashMap<usize, Vec<u64>> = FxHashMap::default();
    for (p, cells) in pieces.iter().enumerate() {
        let root = find(&mut parent, p);
        by_root.entry(root).or_default().extend_from_slice(cells);
    }
    let mut out: Vec<Vec<u64>> = by_root
        .into_values()
        .map(|mut cells| {
            cells.sort_unstable();
            cells.dedup();
            cells
        })
        .collect();
    out.sort_unstable_by_key(|c| c[0]);
    out
}

/// The smallest rectangle holding the cells (linear indices).
fn bounds(plan: &Plan, cells: &[u64]) -> Rect {
    let first = plan.cell(cells[0]);
    let mut r = Rect { x0: first.x, y0: first.y, w: 1, h: 1 };
    for &i in cells {
        let c = plan.cell(i);
        r = r.union(&Rect { x0: c.x, y0: c.y, w: 1, h: 1 });
    }
    r
}

/// The cells of `window` within `reach` of `cells`, as linear indices of the window, ascending.
fn within_reach(plan: &Plan, window: Rect, cells: &[u64]) -> Vec<usize> {
    let r = plan.reach;
    let mut marked = vec![false; window.len()];
    for &i in cells {
        let c = plan.cell(i);
        let around = Rect { x0: c.x, y0: c.y, w: 1, h: 1 }.grown(r, plan.width, plan.height);
        for j in indices(window, around) {
            marked[j] = true;
        }
    }
    marked.iter().enumerate().filter(|(_, m)| **m).map(|(j, _)| j).collect()
}

/// Solves the components of one cluster that no tile solved.
///
/// # Errors
/// The map cannot be read there, or a component's hard clauses contradict each other.
pub fn solve_cluster(
    program: &Program,
    source: &dyn MapSource,
    plan: &Plan,
    cluster: &[u64],
    levels: &Levels,
    settings: &Settings,
) -> Result<Vec<BorderComponent>, TileError> {
    let mut cells = cluster.to_vec();
    loop {
        // Every op within reach of the cells, over a window holding every cell they read.
        let window = bounds(plan, &cells).grown(2 * plan.reach, plan.width, plan.height);
        let w = source.window(window)?;
        let anchors = within_reach(plan, window, &cells);
        let part = ground_part(program, &w.map, w.evidence.as_ref(), anchors, Within::All);
        let lowered = Lowered::new(program, window, &w.map, part, levels, settings.encoding);
        let inside = |i: &u64| cells.binary_search(i).is_ok();
        let (mut chosen, mut grown) = (Vec::new(), Vec::new());
        for k in 0..lowered.len() {
            let found = lowered.cells_of(plan, k);
            if !found.iter().any(inside) {
                continue;
            }
            if !found.iter().all(inside) {
                grown.extend(found);
            } else if !plan.solved_by_a_tile(&found) {
                chosen.push(k);
            }
        }
        if grown.is_empty() {
            let solved = lowered.solve(program, plan, &chosen, true, settings)?;
            return Ok(solved
                .into_iter()
                .map(|s| BorderComponent { first: s.first, tally: s.tally, patches: s.patches })
                .collect());
        }
        cells.extend(grown);
        cells.sort_unstable();
        cells.dedup();
    }
}
