//! The components of a window's grounding: which cells they hold, solving the
//! chosen ones, and their share of the figures.

use super::plan::Plan;
use super::tally::Tally;
use crate::cnf::{Levels, WeightedCnf};
use crate::derive::keep_fused;
use crate::ground::cells::CellVars;
use crate::ground::part::PartGround;
use crate::ground::{AtCell, Grounding};
use crate::ir::Program;
use crate::lower::encode::card::CardEncoding;
use crate::map::{CategoricalMap, Cell, Rect, State};
use crate::solve::components::{partition, Partition};
use crate::solve::{sat, solve_part, Deadline, Part, SolveError};
use rayon::prelude::*;
use rustsat::types::{Lit, Var};

/// How components are solved: the settings of a derivation that change its result or speed.
#[derive(Clone, Copy, Debug, Default)]
pub struct Settings {
    /// How counts are encoded in CNF.
    pub encoding: CardEncoding,
    /// The SAT solver under OLL.
    pub backend: sat::Backend,
    /// When solving stops (components cut off keep the best model found, or their fused states).
    pub deadline: Deadline,
}

/// A window's instances with a variable in their body, lowered, and the components of their CNF.
pub(super) struct Lowered<'a> {
    /// Where the window lies in the map.
    window: Rect,
    map: &'a CategoricalMap,
    g: Grounding,
    cnf: WeightedCnf,
    split: Partition,
}

/// One cell variable of a solved component whose value is not the fused state's:
/// bit 1 is "empty possible", bit 2 "occupied possible" of the state's mask. The two
/// variables of a cell that may stay ∅ can lie in different components.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Patch {
    /// The cell, in the map's coordinates.
    pub cell: Cell,
    /// Which bit of its state's mask.
    pub bit: u8,
    /// Its value in the model.
    pub on: bool,
}

impl Patch {
    /// Sets the patch's bit of a derived state.
    pub fn apply(&self, state: &mut State) {
        let mask = state.mask() & !self.bit | if self.on { self.bit } else { 0 };
        *state = State::from_mask(mask);
    }
}

/// Solved components' share: their figures, and their cell variables whose values are not the fused states'.
pub(super) struct Solved {
    /// The first cell of the component (linear index in the map); of the first one when several are summed.
    pub first: u64,
    /// Components, variables, clauses, bounds and the verdicts of their instances.
    pub tally: Tally,
    /// Cell variables whose value differs from the fused state's.
    pub patches: Vec<Patch>,
}

impl<'a> Lowered<'a> {
    /// Lowers the instances of `part` whose body is not a constant, in grounding order.
    pub fn new(
        program: &Program,
        window: Rect,
        map: &'a CategoricalMap,
        part: PartGround,
        levels: &Levels,
        encoding: CardEncoding,
    ) -> Lowered<'a> {
        let selected: Vec<_> = part
            .ops
            .iter()
            .filter_map(|&(key, at)| match at {
                AtCell::Instance(body, weight) if body.constant().is_none() => Some((key, body, weight)),
                _ => None,
            })
            .collect();
        let g = part.into_grounding(program, map, &selected, levels);
        let cnf = crate::lower::lower(program, &g, encoding);
        let split = partition(cnf.n_vars, cnf.hard.iter().as_slice(), &cnf.soft);
        Lowered { window, map, g, cnf, split }
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.split.len()
    }

    /// The cells of component `k` as linear indices of the map, ascending.
    pub fn cells_of(&self, plan: &Plan, k: usize) -> Vec<u64> {
        let mut cells: Vec<u64> = Vec::new();
        for &v in self.split.vars(k).iter().take_while(|&&v| v < self.g.cells.n_vars()) {
            let (dense, _) = CellVars::decode(Var::new(v));
            let i = plan.index(self.window.to_map(self.g.cells.uncertain()[dense as usize]));
            if cells.last() != Some(&i) {
                cells.push(i);
            }
        }
        cells
    }

    /// Solves the components `chosen` (ascending) and counts their figures:
    /// one [`Solved`] for all of them, or with `apart` one per component.
    ///
    /// # Errors
    /// [`SolveError::Infeasible`] when a component's hard clauses contradict each other.
    pub fn solve(
        &self,
        program: &Program,
        plan: &Plan,
        chosen: &[usize],
        apart: bool,
        settings: &Settings,
    ) -> Result<Vec<Solved>, SolveError> {
        let mut fallback = keep_fused(&self.g, self.map);
        fallback.resize(self.cnf.n_vars as usize, false);
        let results: Vec<Result<Part, SolveError>> = chosen
            .par_iter()
            .map(|&k| {
                solve_part(&self.split, k, &self.cnf, &fallback, &settings.deadline, settings.backend)
                    .map_err(|_| SolveError::Infeasible)
            })
            .collect();
        let mut model = fallback;
        let n_slots = if apart { chosen.len() } else { 1 };
        let mut out: Vec<Solved> =
            (0..n_slots).map(|_| Solved { first: 0, tally: Tally::new(program), patches: Vec::new() }).collect();
        let mut slot_of = vec![u32::MAX; self.split.len()];
        let cell_vars = self.g.cells.n_vars();
        for (n, (&k, result)) in chosen.iter().zip(results).enumerate() {
            let slot = if apart { n } else { 0 };
            slot_of[k] = slot as u32;
            let vars = self.split.vars(k);
            let bound = result?.write(vars, &mut model);
            let s = &mut out[slot];
            if n == 0 || apart {
                s.first = self.cells_of(plan, k).first().copied().unwrap_or(0);
            }
            let t = &mut s.tally;
            t.components += 1;
            t.lower_bound += bound;
            t.aux += vars.iter().filter(|&&v| v >= cell_vars).count() as u64;
            t.hard += self.split.hard(k).len() as u64;
            t.soft += self.split.soft(k).len() as u64;
            for &v in vars.iter().take_while(|&&v| v < cell_vars) {
                let (dense, occupied) = CellVars::decode(Var::new(v));
                let local = self.g.cells.uncertain()[dense as usize];
                let bit = if occupied { 2 } else { 1 };
                let on = model[v as usize];
                if on != (self.map.get(local).mask() & bit != 0) {
                    s.patches.push(Patch { cell: self.window.to_map(local), bit, on });
                }
            }
        }
        let value = |l: Lit| model[l.var().idx()] != l.is_neg();
        for (i, inst) in self.g.instances.iter().enumerate() {
            let Some(lit) = self.cnf.instance_lits[i] else { continue };
            let Some(k) = self.split.component_of(lit.var().idx32()) else { continue };
            let slot = slot_of[k];
            if slot == u32::MAX {
                continue;
            }
            let holds = self.g.formulas.eval(inst.body, &value);
            let weight = self.g.weight(program, i).unwrap_or(0);
            out[slot as usize].tally.judge(program, &self.g.levels, inst.rule as usize, weight, holds);
        }
        Ok(out)
    }
}
