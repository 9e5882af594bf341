//! Grounding a part of the map exactly as a whole-map grounding would, and
//! solving the components it holds.
//!
//! The formula store numbers its nodes in the order they are first built, and
//! that order decides the order of children, hence of Tseitin variables and
//! clauses, hence the model a solver returns among tied optima. Nodes are built
//! by the ops (rule, anchor) that read their cells, and only by those: an op
//! reads nothing beyond its rule's reach. So when every op within reach of a
//! component's cells is ground again, in the whole grounding's order (cells in
//! row order, rules in program order), every node over the component's
//! variables is first built by the same op, in the same sequence, as in the
//! whole grounding, and the nodes keep their relative order. Lowering the
//! component's instances in that order then gives its clauses in the same
//! order over variables in the same relative order: the component's local CNF,
//! and with it the model chosen, is the one a whole-map derivation solves.
//! (Folding never depends on the order of nodes: complements are found among
//! all children of a conjunction, [`crate::ground::formula`].)

use super::ops::{Body, VarCode};
use crate::cnf::{Levels, WeightedCnf};
use crate::ground::cells::CellVars;
use crate::ground::eval::Evaluator;
use crate::ground::formula::{Formulas, NodeId};
use crate::ground::{instance_of, AtCell, Grounding, Instance};
use crate::ir::Program;
use crate::lower::encode::card::CardEncoding;
use crate::map::evidence::Evidence;
use crate::map::CategoricalMap;
use rustc_hash::FxHashMap;
use rustsat::types::{Lit, Var};


/// The ops of some anchors ground over a part of the map.
pub(super) struct Ground {
    pub formulas: Formulas,
    /// The variables of the cells ground over, numbered in grid order.
    pub cells: CellVars,
    /// Per op ground, in grounding order: its key and what the rule has there.
    pub ops: Vec<(u64, AtCell)>,
}

/// Grounds every rule at each cell of `anchors` (ascending linear indices), in
/// the order of a whole grounding, with variables for the cells of `within`
/// (ascending; it must hold every cell the ops read).
pub(super) fn ground(
    program: &Program,
    map: &CategoricalMap,
    evidence: Option<&Evidence>,
    anchors: &[usize],
    within: &[usize],
) -> Ground {
    let cells = CellVars::within(map, program.variable_states(), within);
    let mut formulas = Formulas::new();
    let mut eval = Evaluator::new(program, map, &cells);
    eval.evidence = evidence;
    let n_rules = program.rules.len() as u64;
    let mut ops = Vec::with_capacity(anchors.len() * program.rules.len());
    for &i in anchors {
        let c = map.cell_at(i);
        for (r, rule) in program.rules.iter().enumerate() {
            let at = instance_of(&eval, &mut formulas, rule, c, None);
            if at != AtCell::Nothing {
                ops.push((i as u64 * n_rules + r as u64, at));
            }
        }
    }
    drop(eval);
    Ground { formulas, cells, ops }
}

impl Ground {
    /// The variable code of a CNF variable of a cell.
    pub fn code(&self, map: &CategoricalMap, v: Var) -> VarCode {
        let (dense, occupied) = CellVars::decode(v);
        let cell = self.cells.uncertain()[dense as usize];
        2 * map.index(cell) as u32 + u32::from(occupied)
    }

    /// A body as the session keeps it.
    pub fn body(&self, map: &CategoricalMap, body: NodeId) -> Body {
        match body.constant() {
            Some(b) => Body::Constant(b),
            None => {
                let mut vars: Vec<VarCode> =
                    self.formulas.support(body).iter().map(|l: &Lit| self.code(map, l.var())).collect();
                vars.sort_unstable();
                vars.dedup();
                Body::Vars(vars.into())
            }
        }
    }
}

/// The selected instances of a ground part as a [`Grounding`] of their own,
/// in grounding order, and its weighted CNF.
pub(super) fn lower_selected(
    program: &Program,
    map: &CategoricalMap,
    ground: Ground,
    selected: &[(u64, NodeId, u64)],
    levels: &Levels,
    encoding: CardEncoding,
) -> (Grounding, WeightedCnf) {
    let n_rules = program.rules.len() as u64;
    let mut scaled = FxHashMap::default();
    let mut instances = Vec::with_capacity(selected.len());
    for (n, &(key, body, weight)) in selected.iter().enumerate() {
        let rule = (key % n_rules) as u32;
        if matches!(program.rules[rule as usize].weight, crate::ir::RuleWeight::Scaled(_)) {
            scaled.insert(n as u32, weight);
        }
        let index = (key / n_rules) as usize;
        instances.push(Instance { rule, cell: map.cell_at(index), body });
    }
    let g = Grounding {
        formulas: ground.formulas,
        cells: ground.cells,
        instances,
        scaled,
        dropped: vec![0; program.rules.len()],
        levels: levels.clone(),
    };
    let cnf = crate::lower::lower(program, &g, encoding);
    (g, cnf)
}

