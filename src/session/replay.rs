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
use crate::ground::line_counts::{Area, LineCounts};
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
    // Line counts over the box of the cells read only, not over the whole map.
    eval.lines = LineCounts::within(map, bounding_box(map, within));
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

/// Two keyed SipHash hashers (keys drawn once per session), for 128-bit fingerprints.
pub(super) struct Fingerprints(std::hash::RandomState, std::hash::RandomState);

impl Fingerprints {
    pub fn new() -> Fingerprints {
        Fingerprints(std::hash::RandomState::new(), std::hash::RandomState::new())
    }

    /// A fingerprint of component `k` of `split`: its number of variables, its
    /// hard clauses and softs over its local variables, in order, and the fallback
    /// (fused) value of each variable. The model a solver returns depends on
    /// nothing else, so equal fingerprints (up to a 2⁻¹²⁸ chance) mean the same model.
    pub fn of(
        &self,
        split: &crate::solve::components::Partition,
        k: usize,
        cnf: &WeightedCnf,
        fallback: &[bool],
    ) -> u128 {
        use std::hash::{BuildHasher, Hash, Hasher};
        let mut a = self.0.build_hasher();
        let mut b = self.1.build_hasher();
        let mut feed = |x: u64| {
            x.hash(&mut a);
            x.hash(&mut b);
        };
        let vars = split.vars(k);
        feed(vars.len() as u64);
        for &v in vars {
            feed(u64::from(fallback.get(v as usize).copied().unwrap_or(false)));
        }
        for &i in split.hard(k) {
            let clause = &cnf.hard[i as usize];
            feed(u64::MAX - clause.len() as u64);
            for &l in clause.iter() {
                feed(split.localize(l).lidx() as u64);
            }
        }
        for &i in split.soft(k) {
            let (l, w) = cnf.soft[i as usize];
            feed(split.localize(l).lidx() as u64);
            feed(w);
        }
        (u128::from(a.finish()) << 64) | u128::from(b.finish())
    }
}
