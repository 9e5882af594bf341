//! Grounding a part of the map exactly as a whole-map grounding would.
//!
//! The formula store numbers its nodes in the order they are first built, and
//! that order decides the order of children, hence of Tseitin variables and
//! clauses, hence the model a solver returns among tied optima. Nodes are built
//! by the ops (rule, anchor) that read their cells, and only by those: an op
//! reads nothing beyond its rule's reach ([`crate::ir::Program::reach`]). So
//! when every op within reach of a component's cells is ground again, in the
//! whole grounding's order (cells in row order, rules in program order), every
//! node over the component's variables is first built by the same op, in the
//! same sequence, as in the whole grounding, and the nodes keep their relative
//! order. Lowering the component's instances in that order then gives its
//! clauses in the same order over variables in the same relative order: the
//! component's local CNF, and with it the model chosen, is the one a whole-map
//! derivation solves. (Folding never depends on the order of nodes: complements
//! are found among all children of a conjunction, [`super::formula`].) Live
//! re-derivation ([`crate::session`]) and tiled derivation ([`crate::tile`])
//! rest on this; a window of the map cut out with its cells in the same row
//! order keeps every relative order too.

use super::cells::CellVars;
use super::eval::Evaluator;
use super::formula::{Formulas, NodeId};
use super::line_counts::{Area, LineCounts};
use super::{instance_of, AtCell, Grounding, Instance};
use crate::cnf::Levels;
use crate::ir::{Program, RuleWeight};
use crate::map::evidence::Evidence;
use crate::map::CategoricalMap;
use rustc_hash::FxHashMap;

/// The ops of some anchors ground over a part of the map.
pub(crate) struct PartGround {
    pub formulas: Formulas,
    /// The variables of the cells ground over, numbered in grid order.
    pub cells: CellVars,
    /// Per op with something at its cell, in grounding order: its key
    /// (`anchor index · rules + rule`) and what the rule has there.
    pub ops: Vec<(u64, AtCell)>,
}

/// Which cells of the map get variables.
pub(crate) enum Within<'a> {
    /// Every uncertain cell of the map.
    All,
    /// The cells of this list (ascending linear indices); it must hold every cell the ops read.
    Cells(&'a [usize]),
}

/// Grounds every rule at each cell of `anchors` (ascending linear indices), in
/// the order of a whole grounding, with variables for the cells `within`.
pub(crate) fn ground_part(
    program: &Program,
    map: &CategoricalMap,
    evidence: Option<&Evidence>,
    anchors: impl IntoIterator<Item = usize>,
    within: Within<'_>,
) -> PartGround {
    let (cells, lines) = match within {
        Within::All => (CellVars::new(map, program.variable_states()), LineCounts::new(map)),
        // Line counts over the box of the cells read only, not over the whole map.
        Within::Cells(within) => (
            CellVars::within(map, program.variable_states(), within),
            LineCounts::within(map, bounding_box(map, within)),
        ),
    };
    let mut formulas = Formulas::new();
    let mut eval = Evaluator::new(program, map, &cells);
    eval.evidence = evidence;
    eval.lines = lines;
    let n_rules = program.rules.len() as u64;
    let mut ops = Vec::new();
    for i in anchors {
        let c = map.cell_at(i);
        for (r, rule) in program.rules.iter().enumerate() {
            let at = instance_of(&eval, &mut formulas, rule, c, None);
            if at != AtCell::Nothing {
                ops.push((i as u64 * n_rules + r as u64, at));
            }
        }
    }
    drop(eval);
    PartGround { formulas, cells, ops }
}

/// The smallest box of cells holding the cells of `cells` (linear indices, ascending).
fn bounding_box(map: &CategoricalMap, cells: &[usize]) -> Area {
    let (Some(&first), Some(&last)) = (cells.first(), cells.last()) else {
        return Area { x0: 0, y0: 0, w: 0, h: 0 };
    };
    let w = map.width() as usize;
    let (lo, hi) = cells.iter().fold((usize::MAX, 0), |(lo, hi), &i| (lo.min(i % w), hi.max(i % w)));
    let (y0, y1) = (first / w, last / w);
    Area { x0: lo as i64, y0: y0 as i64, w: (hi - lo + 1) as i64, h: (y1 - y0 + 1) as i64 }
}

impl PartGround {
    /// The selected instances (key, body, weight as written), in grounding order,
    /// as a [`Grounding`] of their own with the given priority levels.
    pub fn into_grounding(
        self,
        program: &Program,
        map: &CategoricalMap,
        selected: &[(u64, NodeId, u64)],
        levels: &Levels,
    ) -> Grounding {
        let n_rules = program.rules.len() as u64;
        let mut scaled = FxHashMap::default();
        let mut instances = Vec::with_capacity(selected.len());
        for (n, &(key, body, weight)) in selected.iter().enumerate() {
            let rule = (key % n_rules) as u32;
            if matches!(program.rules[rule as usize].weight, RuleWeight::Scaled(_)) {
                scaled.insert(n as u32, weight);
            }
            instances.push(Instance { rule, cell: map.cell_at((key / n_rules) as usize), body });
        }
        Grounding {
            formulas: self.formulas,
            cells: self.cells,
            instances,
            scaled,
            dropped: vec![0; program.rules.len()],
            levels: levels.clone(),
        }
    }
}
