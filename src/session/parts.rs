//! The components of a session's weighted CNF, by cell variable, with the
//! model of each, and how an update finds the components it must solve again.

use super::ops::{Body, Entry, Ops, VarCode};
use crate::map::{CategoricalMap, State, StateSet};
use rustc_hash::FxHashSet;

const NONE: u32 = u32::MAX;

/// One component as solved.
#[derive(Clone, Debug, Default)]
pub(super) struct Part {
    /// Its cell variables, ascending.
    pub vars: Vec<VarCode>,
    /// Its proven lower bound (scaled weights).
    pub lower_bound: u64,
    /// A 128-bit hash of its local CNF and fused values ([`super::replay::fingerprint`]):
    /// a component of the new map with the same variables and fingerprint keeps its model.
    pub fingerprint: u128,
    /// Its auxiliary variables, hard clauses and soft literals (for the figures).
    pub aux: u32,
    pub hard: usize,
    pub soft: usize,
}

/// Every component, and the value of every cell variable.
pub(super) struct Parts {
    /// Per variable code, its component (`NONE`: in no clause).
    pub of_var: Vec<u32>,
    pub parts: Vec<Option<Part>>,
    free: Vec<u32>,
    /// Per variable code, its value in the derived map (the fused bit where no component solves it).
    pub model: Vec<bool>,
}

/// Whether the cell of `index` is a variable (uncertain, or revised).
pub(super) fn is_variable(map: &CategoricalMap, variable: StateSet, index: usize) -> bool {
    let s = map.cells()[index];
    s.is_uncertain() || variable.contains(s)
}

/// Whether the variable cell of `index` carries the clause "no new conflicts" (E ∨ O), which joins its two variables.
pub(super) fn joins_bits(map: &CategoricalMap, variable: StateSet, index: usize) -> bool {
    is_variable(map, variable, index) && map.cells()[index] != State::Conflict
}

/// The fused value of a variable: its bit of the cell's fused state.
pub(super) fn fused_bit(map: &CategoricalMap, v: VarCode) -> bool {
    map.cells()[(v / 2) as usize].mask() >> (v % 2) & 1 == 1
}

impl Parts {
    pub fn new(map: &CategoricalMap) -> Parts {
        let n = 2 * map.len();
        Parts {
            of_var: vec![NONE; n],
            parts: Vec::new(),
            free: Vec::new(),
            model: (0..n as u32).map(|v| fused_bit(map, v)).collect(),
        }
    }

    pub fn part_of(&self, v: VarCode) -> Option<u32> {
        let p = self.of_var[v as usize];
        (p != NONE).then_some(p)
    }

    /// Removes a component: its variables belong to none until [`Parts::insert`] gives them one.
    pub fn remove(&mut self, p: u32) -> Option<Part> {
        let part = self.parts.get_mut(p as usize)?.take()?;
        for &v in &part.vars {
            self.of_var[v as usize] = NONE;
        }
        self.free.push(p);
        Some(part)
    }

    pub fn insert(&mut self, part: Part) {
        let p = self.free.pop().unwrap_or(self.parts.len() as u32);
        for &v in &part.vars {
            self.of_var[v as usize] = p;
        }
        if p as usize == self.parts.len() {
            self.parts.push(Some(part));
        } else {
            self.parts[p as usize] = Some(part);
        }
    }

    pub fn iter(&self) -> impl Iterator<Item = &Part> {
        self.parts.iter().flatten()
    }
}

/// Whether a variable occurs in a clause of the new map: it is joined to its
/// sibling by "no new conflicts", or some instance reads it.
fn occurs(map: &CategoricalMap, variable: StateSet, ops: &Ops, v: VarCode) -> bool {
    let i = (v / 2) as usize;
    is_variable(map, variable, i) && (joins_bits(map, variable, i) || !ops.readers[v as usize].is_empty())
}

/// The components of the new map that must be solved again, and the old ones they replace.
pub(super) struct Affected {
    /// The new components' variables, each list ascending, the lists by their first variable.
    pub parts: Vec<Vec<VarCode>>,
    /// The old components to remove.
    pub old: Vec<u32>,
    /// Variables of removed components that belong to no new one (they take their fused bit).
    pub orphans: Vec<VarCode>,
}

/// Starting from `seeds` (every variable near the change, those the changed
/// instances read before and after it included), the components of the new
/// map through them: each variable reached pulls in the rest of its old
/// component, so that the pieces of a component that split are solved again
/// too, and each component of the new map is followed to its end.
pub(super) fn affected(
    map: &CategoricalMap,
    variable: StateSet,
    ops: &Ops,
    parts: &Parts,
    seeds: impl IntoIterator<Item = VarCode>,
) -> Affected {
    let mut queue: Vec<VarCode> = seeds.into_iter().collect();
    let mut seen: FxHashSet<VarCode> = FxHashSet::default();
    let mut old: FxHashSet<u32> = FxHashSet::default();
    let mut result = Affected { parts: Vec::new(), old: Vec::new(), orphans: Vec::new() };
    // Every seed, and every variable of an old component met, is looked at once.
    let mut pending = Vec::new();
    let pull_old = |v: VarCode, old: &mut FxHashSet<u32>, pending: &mut Vec<VarCode>| {
        if let Some(p) = parts.part_of(v) {
            if old.insert(p) {
                if let Some(part) = &parts.parts[p as usize] {
                    pending.extend_from_slice(&part.vars);
                }
            }
        }
    };
    while let Some(seed) = queue.pop().or_else(|| pending.pop()) {
        if !seen.insert(seed) {
            continue;
        }
        pull_old(seed, &mut old, &mut pending);
        if !occurs(map, variable, ops, seed) {
            result.orphans.push(seed);
            continue;
        }
        // A new component: every variable connected to the seed.
        let mut vars = vec![seed];
        let mut stack = vec![seed];
        while let Some(v) = stack.pop() {
            let mut visit = |w: VarCode, stack: &mut Vec<VarCode>, vars: &mut Vec<VarCode>| {
                if seen.insert(w) {
                    stack.push(w);
                    vars.push(w);
                }
            };
            if joins_bits(map, variable, (v / 2) as usize) {
                visit(v ^ 1, &mut stack, &mut vars);
            }
            for key in &ops.readers[v as usize] {
                if let Some(Entry::Instance(i)) = ops.entries.get(key) {
                    if let Body::Vars(read) = &i.body {
                        for &w in read.iter() {
                            visit(w, &mut stack, &mut vars);
                        }
                    }
                }
            }
            pull_old(v, &mut old, &mut pending);
        }
        vars.sort_unstable();
        result.parts.push(vars);
    }
    result.parts.sort_unstable_by_key(|p| p[0]);
    result.old = old.into_iter().collect();
    result.old.sort_unstable();
    result.orphans.sort_unstable();
    result
}
