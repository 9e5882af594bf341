//! What the session adds to grounding a part of the map
//! ([`crate::ground::part`], whose module text says why the result is a whole
//! grounding's): each op's body as the cell variables it reads, the selected
//! instances lowered, and fingerprints of components' local CNFs.

use super::ops::{Body, VarCode};
use crate::cnf::{Levels, WeightedCnf};
use crate::ground::cells::CellVars;
use crate::ground::formula::NodeId;
use crate::ground::part::{ground_part, PartGround, Within};
use crate::ground::Grounding;
use crate::ir::Program;
use crate::lower::encode::card::CardEncoding;
use crate::map::evidence::Evidence;
use crate::map::CategoricalMap;
use rustsat::types::{Lit, Var};

/// The ops of some anchors ground over a part of the map.
pub(super) type Ground = PartGround;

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
    ground_part(program, map, evidence, anchors.iter().copied(), Within::Cells(within))
}

impl PartGround {
    /// The variable code of a CNF variable of a cell.
    pub(super) fn code(&self, map: &CategoricalMap, v: Var) -> VarCode {
        let (dense, occupied) = CellVars::decode(v);
        let cell = self.cells.uncertain()[dense as usize];
        2 * map.index(cell) as u32 + u32::from(occupied)
    }

    /// A body as the session keeps it.
    pub(super) fn body(&self, map: &CategoricalMap, body: NodeId) -> Body {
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
    let g = ground.into_grounding(program, map, selected, levels);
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
