//! The symbolic map: two Boolean variables per uncertain (or revised) cell.
//!
//! An uncertain cell's assumed state is a subset of Θ = {e, o} as a 2-bit
//! mask (SEMANTICS §1): variable `E` = "empty possible" (bit 0), `O` =
//! "occupied possible" (bit 1), so ∅ = ¬E¬O, e = E¬O, o = ¬EO, Θ = EO. The hard
//! constraint "no new conflicts" is the clause (E ∨ O) at every cell whose
//! fused state is Θ; with it, "is empty" at such a cell is the single literal
//! ¬O and "is occupied" is ¬E. A revised fixed cell (`revise empty|occupied`)
//! is a variable too, under the same clause: it may become any state but ∅.

use super::formula::{Formulas, NodeId};
use crate::map::{CategoricalMap, Cell, State, StateSet};
use rustsat::types::{Lit, Var};

/// Which cells are variables, and their CNF variables.
#[derive(Clone, Debug)]
pub struct CellVars {
    /// Per grid cell (linear index): its dense index among the variable cells, or `FIXED`.
    dense: Vec<u32>,
    /// The variable cells in grid order (bottom row first).
    uncertain: Vec<Cell>,
    /// Whether each variable cell may not become ∅ (fused as Θ, or revised).
    no_conflict: Vec<bool>,
}

const FIXED: u32 = u32::MAX;

impl CellVars {
    /// Numbers the cells of `map` whose fused state is in `variable` (the
    /// uncertain ones, and the revised fixed states) in grid order, y = 0
    /// first; the other cells get no variables.
    pub fn new(map: &CategoricalMap, variable: StateSet) -> CellVars {
        let mut dense = Vec::with_capacity(map.len());
        let mut uncertain = Vec::new();
        let mut no_conflict = Vec::new();
        for (i, s) in map.cells().iter().enumerate() {
            if s.is_uncertain() || variable.contains(*s) {
                dense.push(uncertain.len() as u32);
                uncertain.push(map.cell_at(i));
                no_conflict.push(*s != State::Conflict);
            } else {
                dense.push(FIXED);
            }
        }
        CellVars { dense, uncertain, no_conflict }
    }

    /// [`CellVars::new`] restricted to the cells of `within` (linear indices,
    /// ascending): the others get no variables. The variable cells keep their
    /// grid order, so the numbering is that of the whole map with the other cells
    /// left out (live re-derivation grounds a part of the map so).
    pub fn within(map: &CategoricalMap, variable: StateSet, within: &[usize]) -> CellVars {
        debug_assert!(within.windows(2).all(|w| w[0] < w[1]));
        let mut dense = vec![FIXED; map.len()];
        let mut uncertain = Vec::new();
        let mut no_conflict = Vec::new();
        for &i in within {
            let s = &map.cells()[i];
            if s.is_uncertain() || variable.contains(*s) {
                dense[i] = uncertain.len() as u32;
                uncertain.push(map.cell_at(i));
                no_conflict.push(*s != State::Conflict);
            }
        }
        CellVars { dense, uncertain, no_conflict }
    }

    /// The variable cells (uncertain, or revised), in the order of their variables.
    pub fn uncertain(&self) -> &[Cell] {
        &self.uncertain
    }

    /// Whether the `dense`-th variable cell may not become ∅: it was fused as Θ, or it is revised.
    pub fn excludes_conflict(&self, dense: u32) -> bool {
        self.no_conflict[dense as usize]
    }

    /// Number of CNF variables used by cells (two per uncertain cell).
    pub fn n_vars(&self) -> u32 {
        2 * self.uncertain.len() as u32
    }

    /// The dense index of a cell, `None` for fixed cells.
    pub fn dense_index(&self, map: &CategoricalMap, c: Cell) -> Option<u32> {
        let d = self.dense[map.index(c)];
        (d != FIXED).then_some(d)
    }

    /// "Empty possible" of the `dense`-th uncertain cell.
    pub fn empty_var(dense: u32) -> Var {
        Var::new(2 * dense)
    }

    /// "Occupied possible" of the `dense`-th uncertain cell.
    pub fn occupied_var(dense: u32) -> Var {
        Var::new(2 * dense + 1)
    }

    /// For a cell variable: the dense cell index and whether it is the "occupied" bit.
    pub fn decode(var: Var) -> (u32, bool) {
        (var.idx32() / 2, var.idx32() % 2 == 1)
    }

    /// The formula "the assumed state of `c` is in `states`".
    pub fn is_in(&self, f: &mut Formulas, map: &CategoricalMap, c: Cell, states: StateSet) -> NodeId {
        let fused = *map.get(c);
        match self.dense_index(map, c) {
            None => f.constant(states.contains(fused)),
            Some(d) => {
                // A cell fused as Θ (or revised) can never be assumed ∅: that point of the truth table is a don't-care.
                let possible = if fused != State::Conflict {
                    StateSet::single(State::Conflict).complement()
                } else {
                    StateSet::ALL
                };
                state_formula(f, Self::empty_var(d).pos_lit(), Self::occupied_var(d).pos_lit(), states, possible)
            }
        }
    }

    /// The assumed state encoded by the two bits.
    pub fn state_of(empty_possible: bool, occupied_possible: bool) -> State {
        State::from_mask(empty_possible as u8 | (occupied_possible as u8) << 1)
    }
}

/// The smallest formula over E and O that is true exactly on the states of
/// `states`, at the points of `possible` (the other points are don't-cares).
fn state_formula(f: &mut Formulas, e: Lit, o: Lit, states: StateSet, possible: StateSet) -> NodeId {
    // Candidates in order of size; the sixteen functions of two variables are all here.
    type Truth = fn(bool, bool) -> bool;
    type Build = fn(&mut Formulas, Lit, Lit) -> NodeId;
    let candidates: [(Truth, Build); 16] = [
        (|_, _| false, |f, _, _| f.constant(false)),
        (|_, _| true, |f, _, _| f.constant(true)),
        (|e, _| e, |f, e, _| f.lit(e)),
        (|e, _| !e, |f, e, _| f.lit(!e)),
        (|_, o| o, |f, _, o| f.lit(o)),
        (|_, o| !o, |f, _, o| f.lit(!o)),
        (|e, o| e && o, |f, e, o| and2(f, e, o)),
        (|e, o| e && !o, |f, e, o| and2(f, e, !o)),
        (|e, o| !e && o, |f, e, o| and2(f, !e, o)),
        (|e, o| !e && !o, |f, e, o| and2(f, !e, !o)),
        (|e, o| e || o, |f, e, o| or2(f, e, o)),
        (|e, o| e || !o, |f, e, o| or2(f, e, !o)),
        (|e, o| !e || o, |f, e, o| or2(f, !e, o)),
        (|e, o| !e || !o, |f, e, o| or2(f, !e, !o)),
        (
            |e, o| e != o,
            |f, e, o| {
                let a = or2(f, e, o);
                let b = or2(f, !e, !o);
                f.and([a, b])
            },
        ),
        (
            |e, o| e == o,
            |f, e, o| {
                let a = or2(f, e, !o);
                let b = or2(f, !e, o);
                f.and([a, b])
            },
        ),
    ];
    for (truth, build) in candidates {
        let fits = possible.iter().all(|s| {
            let m = s.mask();
            truth(m & 1 == 1, m & 2 == 2) == states.contains(s)
        });
        if fits {
            return build(f, e, o);
        }
    }
    unreachable!("the sixteen candidates cover every Boolean function of two variables")
}

fn and2(f: &mut Formulas, a: Lit, b: Lit) -> NodeId {
    let (a, b) = (f.lit(a), f.lit(b));
    f.and([a, b])
}

fn or2(f: &mut Formulas, a: Lit, b: Lit) -> NodeId {
    let (a, b) = (f.lit(a), f.lit(b));
    f.or([a, b])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Grid;

    /// Every query set at both kinds of uncertain cell agrees with the mask semantics.
    #[test]
    fn state_formulas_match_masks() {
        for fused in [State::Unknown, State::Conflict] {
            let map = Grid::filled(1, 1, fused);
            let vars = CellVars::new(&map, StateSet::UNCERTAIN);
            for bits in 0u8..16 {
                let states = StateSet::from_bits(bits);
                let mut f = Formulas::new();
                let node = vars.is_in(&mut f, &map, Cell::new(0, 0), states);
                for assumed in State::ALL {
                    if fused == State::Unknown && assumed == State::Conflict {
                        continue; // excluded by the hard constraint
                    }
                    let m = assumed.mask();
                    let value = |l: Lit| {
                        let bit = if l.var() == CellVars::empty_var(0) { m & 1 } else { (m >> 1) & 1 };
                        (bit == 1) != l.is_neg()
                    };
                    assert_eq!(f.eval(node, &value), states.contains(assumed), "{fused} {states} {assumed}");
                }
            }
        }
    }

    #[test]
    fn empty_and_occupied_are_single_literals_at_unknown_cells() {
        let map = Grid::filled(1, 1, State::Unknown);
        let vars = CellVars::new(&map, StateSet::UNCERTAIN);
        let mut f = Formulas::new();
        let e = vars.is_in(&mut f, &map, Cell::new(0, 0), StateSet::single(State::Empty));
        assert!(matches!(f.node(e), super::super::formula::Node::Lit(_)));
    }
}
