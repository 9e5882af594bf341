//! The first pass: one tile ground over its window, its whole components
//! solved, the pieces of the components that cross its border handed on.

use super::components::{Lowered, Patch, Settings};
use super::plan::Plan;
use super::tally::Tally;
use super::TileError;
use crate::cnf::Levels;
use crate::ground::formula::NodeId;
use crate::ground::part::{ground_part, Within};
use crate::ground::{AtCell, MAX_LISTED};
use crate::ir::{Program, RuleWeight};
use crate::map::{CategoricalMap, Cell, MapSource, Rect};

/// What one tile found.
#[derive(Clone, Debug)]
pub struct TileOutcome {
    /// The tile's core.
    pub core: Rect,
    /// The derived states of the core's cells as far as this tile solved them
    /// (cells of components solved elsewhere keep their fused states until patched).
    pub derived: CategoricalMap,
    /// Cell variables outside the core whose value this tile's components changed.
    pub patches: Vec<Patch>,
    /// The cells (linear indices, ascending) of each component piece that holds a core
    /// cell and reaches past the settled area: a part of a component the second pass solves.
    pub crossing: Vec<Vec<u64>>,
    /// The figures of the ops anchored in the core and of the components solved here.
    pub tally: Tally,
    /// Hard instances anchored in the core that fold to false: (op key in the map, cell), the first
    /// [`MAX_LISTED`] in grounding order.
    pub violations: Vec<(u64, Cell)>,
    /// How many there are in all.
    pub violated: u64,
    /// The core's cells: fused as Θ or ∅, derived as Θ or ∅ (as far as this tile solved them), changed.
    pub counts: [u64; 3],
}

/// The anchors of `r` (a rectangle of the window `window`) as linear indices of the window, in row order.
pub(super) fn indices(window: Rect, r: Rect) -> impl Iterator<Item = usize> {
    let w = window.w as usize;
    let (x0, y0) = ((r.x0 - window.x0) as usize, (r.y0 - window.y0) as usize);
    (y0..y0 + r.h as usize).flat_map(move |y| (x0..x0 + r.w as usize).map(move |x| y * w + x))
}

/// Grounds tile `k` of `plan`, solves the components it finds whole and owns, and counts its ops.
///
/// # Errors
/// The map cannot be read there, or a component's hard clauses contradict each other.
pub fn solve_tile(
    program: &Program,
    source: &dyn MapSource,
    plan: &Plan,
    k: usize,
    levels: &Levels,
    settings: &Settings,
) -> Result<TileOutcome, TileError> {
    let (core, window, settled) = (plan.core(k), plan.window(k), plan.settled(k));
    let w = source.window(window)?;
    let part = ground_part(program, &w.map, w.evidence.as_ref(), indices(window, plan.anchors(k)), Within::All);
    let mut tally = Tally::new(program);
    let (mut violations, mut violated) = (Vec::new(), 0);
    let n_rules = program.rules.len() as u64;
    for &(key, at) in &part.ops {
        let cell = window.to_map(w.map.cell_at((key / n_rules) as usize));
        if !core.contains(cell) {
            continue;
        }
        let rule = (key % n_rules) as usize;
        let out = &mut tally.per_rule[rule];
        match at {
            AtCell::Nothing => {}
            AtCell::Dropped => out.dropped += 1,
            AtCell::Instance(body, weight) => {
                out.instances += 1;
                let hard = program.rules[rule].weight == RuleWeight::Hard;
                if hard && body == NodeId::FALSE {
                    if violations.len() < MAX_LISTED {
                        violations.push((plan.index(cell) * n_rules + rule as u64, cell));
                    }
                    violated += 1;
                }
                if !hard {
                    tally.totals[rule] += u128::from(weight);
                }
                if let Some(holds) = body.constant() {
                    tally.judge(program, levels, rule, weight, holds);
                    if !holds {
                        let r = &program.rules[rule];
                        let own = if hard { 0 } else { weight };
                        tally.lower_bound += own * levels.scale_of(r.priority);
                    }
                }
            }
        }
    }
    let variable = program.variable_states();
    tally.cells = indices(window, core)
        .filter(|&i| {
            let s = w.map.cells()[i];
            s.is_uncertain() || variable.contains(s)
        })
        .count() as u64;
    let lowered = Lowered::new(program, window, &w.map, part, levels, settings.encoding);
    let (mut chosen, mut crossing, mut patches_found) = (Vec::new(), Vec::new(), Vec::new());
    for c in 0..lowered.len() {
        let cells = lowered.cells_of(plan, c);
        let Some(&first) = cells.first() else { continue };
        if cells.iter().all(|&i| settled.contains(plan.cell(i))) {
            if plan.tile_of(plan.cell(first)) == k {
                chosen.push(c);
            }
        } else if cells.iter().any(|&i| core.contains(plan.cell(i))) {
            crossing.push(cells);
        }
    }
    // Solved together: one sum.
    for solved in lowered.solve(program, plan, &chosen, false, settings)? {
        tally.add(&solved.tally);
        patches_found.extend(solved.patches);
    }
    let mut derived = w.map.crop(Rect { x0: core.x0 - window.x0, y0: core.y0 - window.y0, ..core });
    let mut patches = Vec::new();
    for p in patches_found {
        if core.contains(p.cell) {
            p.apply(derived.get_mut(core.to_local(p.cell)));
        } else {
            patches.push(p);
        }
    }
    let fused = w.map.crop(Rect { x0: core.x0 - window.x0, y0: core.y0 - window.y0, ..core });
    let mut counts = [0u64; 3];
    for (f, d) in fused.cells().iter().zip(derived.cells()) {
        counts[0] += u64::from(f.is_uncertain());
        counts[1] += u64::from(d.is_uncertain());
        counts[2] += u64::from(f != d);
    }
    Ok(TileOutcome { core, derived, patches, crossing, tally, violations, violated, counts })
}

/// The weights as written of the soft instances anchored in tile `k`'s core, per rule
/// (for the priority levels, which must be known before any tile is lowered).
///
/// # Errors
/// The map cannot be read there.
pub fn tile_totals(program: &Program, source: &dyn MapSource, plan: &Plan, k: usize) -> Result<Vec<u128>, TileError> {
    let core = plan.core(k);
    let window = core.grown(plan.reach, plan.width, plan.height);
    let w = source.window(window)?;
    let part = ground_part(program, &w.map, w.evidence.as_ref(), indices(window, core), Within::All);
    let n_rules = program.rules.len() as u64;
    let mut totals = vec![0u128; program.rules.len()];
    for &(key, at) in &part.ops {
        let rule = (key % n_rules) as usize;
        if let AtCell::Instance(_, weight) = at {
            if program.rules[rule].weight != RuleWeight::Hard {
                totals[rule] += u128::from(weight);
            }
        }
    }
    Ok(totals)
}
