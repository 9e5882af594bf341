//! Live re-derivation: a [`Session`] keeps a program, a fused map, what
//! grounding found at every cell and the solution of every component, and
//! after a change of some cells grounds and solves again only what the change
//! can reach.
//!
//! An update of the cells Δ
//!
//! 1. grounds again every op (rule at an anchor cell) within the program's
//!    reach ([`Program::reach`]) of Δ, and keeps, per op, its weight and the
//!    cell variables its body reads;
//! 2. finds the components of the new map's weighted CNF that have a variable
//!    within twice the reach of Δ (an op reads at most the reach away, so
//!    farther components have the same clauses as before), together with
//!    every component the old components there split or merged into;
//! 3. grounds every op within reach of those components' cells again, in the
//!    order of a whole grounding, lowers the components' instances and solves
//!    each component whose clauses differ from before (a component with the
//!    same variables, clauses and fused values keeps its model);
//! 4. reports the cells whose derived state changed.
//!
//! **Why the result is the whole derivation's, ties included.** SEMANTICS
//! §3.8: each component is solved from its own CNF (its variables in ascending
//! order, its clauses and softs in their original order), and the model chosen
//! among tied optima depends only on that CNF. The formula store numbers its
//! nodes in the order they are first built, and that order decides the order
//! of children, hence of Tseitin variables and clauses. Nodes over a cell's
//! variables are built only by the ops that read the cell, and an op reads
//! nothing beyond its rule's reach; so when every op within reach of a
//! component's cells is ground again in the whole grounding's order, every node
//! over the component's variables is first built by the same op, in the same
//! sequence, and the nodes keep their relative order. Lowering the component's
//! instances in that order gives its clauses in the same order over variables
//! in the same relative order. Folding never depends on the order of nodes
//! (complements are found among all children of a conjunction). The property
//! tests (`tests/it/solve/session.rs`) compare every figure after random
//! sequences of updates with a whole derivation, and `gridlore bench live`
//! checks the last map of its run.
//!
//! The result equals [`crate::derive::derive`] of the new map bit for bit:
//! derived map, falsified and satisfied weight, lower bound, per-rule figures
//! and sizes. Two cases derive the whole map again: when the change moves the
//! scale of a priority level (SEMANTICS §3.4: the scales depend on the total
//! weight of every level below, so every soft weight changes), and — on every
//! update — for programs with a rule `for each` region (a region's cells and
//! size depend on the map however far it extends). The session has no timeout:
//! every component is solved to optimality.
//!
//! ```
//! use gridlore::session::{Session, SessionOptions};
//! use gridlore::map::{Cell, Grid, State};
//!
//! let program = gridlore::check::analyse(gridlore::OFFICE_RULES, &[]).unwrap().program;
//! let mut map = Grid::filled(12, 8, State::Empty);
//! for x in 0..12 {
//!     *map.get_mut(Cell::new(x, 4)) = State::Occupied;
//! }
//! let mut session = Session::new(program, map, None, SessionOptions::default()).unwrap();
//! // A gap opens in the wall; the rules close it again.
//! let update = session.set_states(&[(Cell::new(5, 4), State::Unknown)]).unwrap();
//! assert_eq!(session.derived().get(Cell::new(5, 4)), &State::Occupied);
//! assert!(update.changed.is_empty(), "the derived map is as before");
//! ```

pub mod grids;
pub mod log_replay;
mod ops;
mod parts;
mod replay;

use crate::cnf::Levels;
use crate::derive::{keep_fused, Derivation, DeriveError, DeriveOptions, Stats, Uncertified};
use crate::ground::cells::CellVars;
use crate::ground::formula::NodeId;
use crate::ground::{levels_of, AtCell, GroundError, Violation, MAX_LISTED};
use crate::ir::{Program, RuleWeight};
use crate::lower::encode::card::CardEncoding;
use crate::map::evidence::Evidence;
use crate::map::{CategoricalMap, Cell, Mass, State};
use crate::solve::components::partition;
use crate::solve::{sat, solve_part, Deadline, Part as Solved, SolveError};
use ops::{Body, Entry, Instance, OpKey, Ops, VarCode};
use parts::{fused_bit, is_variable, Part, Parts};
use rayon::prelude::*;
use rustc_hash::{FxHashMap, FxHashSet};
use std::time::Instant;

/// How a session grounds and solves: the settings of [`DeriveOptions`] that
/// change the result or the speed (there is no timeout and no memory limit).
#[derive(Clone, Debug, Default)]
pub struct SessionOptions {
    /// How counts are encoded in CNF.
    pub encoding: CardEncoding,
    /// The SAT solver under OLL.
    pub backend: sat::Backend,
    /// Worker threads for solving the components of an update; 0: one per core.
    pub threads: usize,
}

impl SessionOptions {
    /// The options of a derivation that a session reproduces: its encoding, back-end and threads.
    pub fn of(options: &DeriveOptions) -> SessionOptions {
        SessionOptions { encoding: options.encoding, backend: options.solve.backend, threads: options.solve.threads }
    }

    /// The derivation options whose result a session equals (with `evidence` as the map's masses).
    pub fn derive_options(&self, evidence: Option<std::sync::Arc<Evidence>>) -> DeriveOptions {
        let mut options = DeriveOptions { encoding: self.encoding, evidence, ..DeriveOptions::default() };
        options.solve.backend = self.backend;
        options.solve.threads = self.threads;
        options
    }
}

/// What one update did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Update {
    /// The cells whose derived state changed, in row order.
    pub changed: Vec<Cell>,
    /// The cells whose fused state or masses the update changed.
    pub fused_changed: usize,
    /// Ops (a rule at a cell) ground again, counting both passes.
    pub reground: usize,
    /// Components solved again (a component near the change whose variables and clauses are as before keeps its model).
    pub resolved: usize,
    /// True when the whole map was derived again (a priority level's scale changed, or the program has region rules).
    pub whole: bool,
    /// Wall-clock seconds of the update.
    pub seconds: f64,
}

/// Why a session could not be made or updated.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum SessionError {
    /// Deriving the new map failed (a hard rule the map contradicts, infeasible hard rules, weights beyond 64 bits).
    /// The session is left as it was before the update.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Derive(#[from] DeriveError),
    /// A cell outside the map: `set_states(&[(Cell::new(40, 0), ..)])` on a 30-cell-wide map.
    #[error("cell {cell} lies outside the {width} × {height} map")]
    #[diagnostic(code(gridlore::session::outside))]
    Outside {
        /// The cell.
        cell: Cell,
        /// The map's width.
        width: u32,
        /// The map's height.
        height: u32,
    },
}

/// A program and a map, derived, kept up to date as cells change (see the [module](self)).
pub struct Session {
    program: Program,
    options: SessionOptions,
    /// The program's reach; `None` for region rules (then every update derives the whole map).
    reach: Option<u32>,
    map: CategoricalMap,
    evidence: Option<Evidence>,
    derived: CategoricalMap,
    ops: Ops,
    parts: Parts,
    levels: Levels,
    /// With region rules: the last whole derivation.
    whole: Option<Derivation>,
    fingerprints: replay::Fingerprints,
    pool: rayon::ThreadPool,
}

impl Session {
    /// Derives `map` (with its masses, if it came as a mass map) and keeps everything an update needs.
    ///
    /// # Errors
    /// Those of [`crate::derive::derive`] on the map (a hard rule it contradicts, infeasible hard rules,
    /// weights beyond 64 bits), or worker threads that cannot start.
    pub fn new(
        program: Program,
        map: CategoricalMap,
        evidence: Option<Evidence>,
        options: SessionOptions,
    ) -> Result<Session, SessionError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(options.threads)
            .build()
            .map_err(|_| DeriveError::Solve(SolveError::Threads(options.threads)))?;
        let reach = program.reach().radius();
        let mut session = Session {
            ops: Ops::new(&program, map.len()),
            parts: Parts::new(&map),
            derived: map.clone(),
            levels: Levels::default(),
            whole: None,
            fingerprints: replay::Fingerprints::new(),
            program,
            options,
            reach,
            map,
            evidence,
            pool,
        };
        let all: Vec<usize> = (0..session.map.len()).collect();
        session.refresh(&all, true)?;
        Ok(session)
    }

    /// The program.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// The fused map as updated so far.
    pub fn map(&self) -> &CategoricalMap {
        &self.map
    }

    /// The fused masses the rules read, if the session has any.
    pub fn evidence(&self) -> Option<&Evidence> {
        self.evidence.as_ref()
    }

    /// The derived map of the current fused map.
    pub fn derived(&self) -> &CategoricalMap {
        match &self.whole {
            Some(d) => &d.derived,
            None => &self.derived,
        }
    }

    /// The derivation of the current map, as [`crate::derive::derive`] gives it (its seconds are zero).
    pub fn derivation(&self) -> Derivation {
        if let Some(d) = &self.whole {
            let mut d = d.clone();
            d.stats.seconds = Default::default();
            return d;
        }
        let t = &self.ops.tally;
        let lower_bound = t.offset + self.parts.iter().map(|p| p.lower_bound).sum::<u64>();
        let levels = crate::derive::level_outcomes(&self.levels, t.falsified, lower_bound);
        let variable = self.program.variable_states();
        let cells = (0..self.map.len()).filter(|&i| is_variable(&self.map, variable, i)).count() as u32;
        let stats = Stats {
            instances: t.per_rule.iter().map(|r| r.instances).sum(),
            variables: 2 * cells + self.parts.iter().map(|p| p.aux).sum::<u32>(),
            hard_clauses: self.parts.iter().map(|p| p.hard).sum(),
            soft_literals: self.parts.iter().map(|p| p.soft).sum(),
            components: self.parts.iter().count(),
            seconds: Default::default(),
        };
        Derivation {
            derived: self.derived.clone(),
            optimal: lower_bound == t.falsified,
            satisfied_weight: t.satisfied,
            falsified_weight: t.falsified,
            lower_bound,
            levels,
            per_rule: t.per_rule.clone(),
            stats,
        }
    }

    /// Sets the fused state of some cells (their masses, if the session has any, become one-hot)
    /// and derives again what they can reach.
    ///
    /// # Errors
    /// A cell outside the map, or those of [`Session::new`] on the new map: then the session is as before.
    pub fn set_states(&mut self, cells: &[(Cell, State)]) -> Result<Update, SessionError> {
        let changes: Vec<(Cell, State, Option<Mass>)> =
            cells.iter().map(|&(c, s)| (c, s, self.evidence.as_ref().map(|_| Mass::categorical(s)))).collect();
        self.apply(&changes)
    }

    /// Sets the fused masses of some cells (and their states, the masses' categorization, SEMANTICS §1.5),
    /// and derives again what they can reach.
    ///
    /// # Errors
    /// As [`Session::set_states`].
    pub fn set_masses(&mut self, cells: &[(Cell, Mass)]) -> Result<Update, SessionError> {
        if self.evidence.is_none() {
            self.evidence = Some(Evidence::of_states(&self.map));
        }
        let changes: Vec<(Cell, State, Option<Mass>)> =
            cells.iter().map(|(c, m)| (*c, m.categorize(), Some(*m))).collect();
        self.apply(&changes)
    }

    fn apply(&mut self, changes: &[(Cell, State, Option<Mass>)]) -> Result<Update, SessionError> {
        let start = Instant::now();
        for (c, _, _) in changes {
            if !self.map.contains(i64::from(c.x), i64::from(c.y)) {
                return Err(SessionError::Outside { cell: *c, width: self.map.width(), height: self.map.height() });
            }
        }
        // The old values of every cell changed (the first time it is named), to go back on an error.
        let mut old: FxHashMap<usize, (State, Option<[u16; 4]>)> = FxHashMap::default();
        for (c, s, m) in changes {
            let i = self.map.index(*c);
            let before = (self.map.cells()[i], self.evidence.as_ref().map(|e| e.units(*c)));
            let mut changed = before.0 != *s;
            *self.map.get_mut(*c) = *s;
            if let (Some(e), Some(m)) = (&mut self.evidence, m) {
                changed |= e.set(*c, m);
            }
            if changed {
                old.entry(i).or_insert(before);
            }
        }
        let mut changed: Vec<usize> = old.keys().copied().collect();
        changed.sort_unstable();
        let result = self.refresh(&changed, false);
        match result {
            Ok(mut update) => {
                update.seconds = start.elapsed().as_secs_f64();
                Ok(update)
            }
            Err(e) => {
                for (&i, (s, units)) in &old {
                    let c = self.map.cell_at(i);
                    *self.map.get_mut(c) = *s;
                    if let (Some(ev), Some(q)) = (&mut self.evidence, units) {
                        ev.set(c, &Mass(q.map(|u| f64::from(u) / f64::from(crate::map::evidence::UNITS))));
                    }
                }
                // The old map was derived before: deriving what the change reached again restores it.
                if self.refresh(&changed, false).is_err() {
                    let all: Vec<usize> = (0..self.map.len()).collect();
                    self.refresh(&all, true)?;
                }
                Err(e)
            }
        }
    }

    /// Derives again what a change of the cells `changed` (linear indices, ascending) can reach,
    /// the map and masses already changed; `whole`: everything.
    fn refresh(&mut self, changed: &[usize], whole: bool) -> Result<Update, SessionError> {
        let Some(r) = self.reach else { return self.rederive_whole(changed.len()) };
        let mut update = Update { fused_changed: changed.len(), ..Update::default() };
        if changed.is_empty() && !whole {
            return Ok(update);
        }
        let n_cells = self.map.len();
        let all = || (0..n_cells).collect::<Vec<usize>>();
        let n_rules = self.program.rules.len();
        let variable = self.program.variable_states();
        // 1. The ops that read a changed cell, ground again.
        let (anchors, near) = if whole {
            (all(), all())
        } else {
            let anchors = dilate(&self.map, changed.iter().copied(), r);
            let near = dilate(&self.map, anchors.iter().copied(), r);
            (anchors, near)
        };
        let evidence = self.evidence.as_ref();
        let first = replay::ground(&self.program, &self.map, evidence, &anchors, &near);
        update.reground += anchors.len() * n_rules;
        let mut fresh: FxHashMap<OpKey, Entry> = FxHashMap::default();
        let mut violated: Vec<(usize, Cell)> = Vec::new();
        for (key, at) in &first.ops {
            let rule = self.ops.rule_of(*key);
            let entry = match *at {
                AtCell::Nothing => continue,
                AtCell::Dropped => Entry::Dropped,
                AtCell::Instance(body, weight) => {
                    let hard = self.program.rules[rule].weight == RuleWeight::Hard;
                    if hard && body == NodeId::FALSE {
                        violated.push((rule, self.map.cell_at((*key / n_rules as u64) as usize)));
                    }
                    let weight = (!hard).then_some(weight);
                    Entry::Instance(Instance { body: first.body(&self.map, body), weight, holds: body == NodeId::TRUE })
                }
            };
            fresh.insert(*key, entry);
        }
        if !violated.is_empty() {
            let violations = violated
                .iter()
                .take(MAX_LISTED)
                .map(|(r, c)| Violation { rule: self.program.rules[*r].name.clone(), cell: *c, why: Vec::new() })
                .collect();
            let e = GroundError::HardRuleViolated { violations, total: violated.len() };
            let e = crate::derive::with_reasons(&self.program, &self.map, evidence, e);
            return Err(DeriveError::Ground(e).into());
        }
        let keys: Vec<OpKey> =
            anchors.iter().flat_map(|&i| (0..n_rules).map(move |r| (i * n_rules + r) as OpKey)).collect();
        let mut totals = self.ops.totals.clone();
        for key in &keys {
            let rule = self.ops.rule_of(*key);
            if let Some(Entry::Instance(i)) = self.ops.entries.get(key) {
                totals[rule] -= u128::from(i.weight.unwrap_or(0));
            }
            if let Some(Entry::Instance(i)) = fresh.get(key) {
                totals[rule] += u128::from(i.weight.unwrap_or(0));
            }
        }
        let levels = levels_of(&self.program, &totals).map_err(|e| SessionError::Derive(e.into()))?;
        let whole = whole || levels != self.levels;
        update.whole = whole;

        // Commit: the new entries, with the old ones' share of the figures taken out.
        let mut seeds: Vec<VarCode> = Vec::new();
        let mut touched: FxHashSet<OpKey> = FxHashSet::default();
        for key in keys {
            let entry = fresh.remove(&key);
            if let Some(old) = self.ops.replace(key, entry) {
                if !whole {
                    self.ops.count(&self.program, &self.levels, key, &old, false);
                }
                if let Entry::Instance(Instance { body: Body::Vars(vars), .. }) = &old {
                    seeds.extend_from_slice(vars);
                }
            }
            touched.insert(key);
        }
        drop(first);
        // 2. The components to solve again.
        if whole {
            seeds.extend(0..2 * self.map.len() as u32);
        } else {
            for &i in &near {
                if is_variable(&self.map, variable, i) {
                    seeds.extend([2 * i as u32, 2 * i as u32 + 1]);
                }
            }
            for &i in changed {
                seeds.extend([2 * i as u32, 2 * i as u32 + 1]);
            }
        }
        let affected = parts::affected(&self.map, variable, &self.ops, &self.parts, seeds);
        // 3. Every op within reach of their cells, ground again in order; their instances lowered and solved.
        let (anchors, near) =
            if whole { (all(), all()) } else { replay_area(&self.map, affected.parts.iter().flatten().copied(), r) };
        let second = replay::ground(&self.program, &self.map, evidence, &anchors, &near);
        update.reground += anchors.len() * n_rules;
        let mut member: FxHashMap<VarCode, usize> = FxHashMap::default();
        for (j, vars) in affected.parts.iter().enumerate() {
            member.extend(vars.iter().map(|&v| (v, j)));
        }
        let mut selected: Vec<(OpKey, NodeId, u64)> = Vec::new();
        for (key, at) in &second.ops {
            let AtCell::Instance(body, weight) = *at else { continue };
            if body.constant().is_some() {
                continue;
            }
            let kept = second.body(&self.map, body);
            let Body::Vars(vars) = &kept else { continue };
            if !member.contains_key(&vars[0]) {
                continue;
            }
            // The op as the first pass (or an earlier update) left it: the same cells read.
            let same = matches!(self.ops.entries.get(key), Some(Entry::Instance(i)) if i.body == kept);
            if !same {
                return Err(internal(format!("the instance of op {key} read other cells when ground again")));
            }
            selected.push((*key, body, weight));
        }
        let (g, cnf) =
            replay::lower_selected(&self.program, &self.map, second, &selected, &levels, self.options.encoding);
        let split = partition(cnf.n_vars, cnf.hard.iter().as_slice(), &cnf.soft);
        let mut fallback = keep_fused(&g, &self.map);
        fallback.resize(cnf.n_vars as usize, false);
        let cell_vars = g.cells.n_vars() as usize;
        let var_of = |code: VarCode| replay_var(&g.cells, &self.map, code);
        let mut index = Vec::with_capacity(affected.parts.len());
        for vars in &affected.parts {
            let k = var_of(vars[0]).and_then(|v| split.component_of(v as u32));
            let Some(k) = k else { return Err(internal("a component has no clause".into())) };
            let cells_in = split.vars(k).iter().filter(|&&v| (v as usize) < cell_vars).count();
            if cells_in != vars.len() {
                return Err(internal(format!(
                    "a component has {} cell variables in its clauses, {} by its instances",
                    cells_in,
                    vars.len()
                )));
            }
            index.push(k);
        }
        // A component with the variables and the local CNF it had keeps its model:
        // the solver would return the same one.
        let fingerprints: Vec<u128> = index.iter().map(|&k| self.fingerprints.of(&split, k, &cnf, &fallback)).collect();
        let kept: Vec<Option<u64>> = affected
            .parts
            .iter()
            .zip(&fingerprints)
            .map(|(vars, f)| {
                let old = self.parts.part_of(vars[0]).and_then(|p| self.parts.parts[p as usize].as_ref())?;
                (old.fingerprint == *f && old.vars == *vars).then_some(old.lower_bound)
            })
            .collect();
        let backend = self.options.backend;
        let solved: Vec<Option<Result<Solved, SolveError>>> = self.pool.install(|| {
            index
                .par_iter()
                .zip(&kept)
                .map(|(&k, kept)| {
                    kept.is_none().then(|| {
                        solve_part(&split, k, &cnf, &fallback, &Deadline::NONE, backend)
                            .map_err(|_| SolveError::Infeasible)
                    })
                })
                .collect()
        });
        let mut model = fallback;
        let mut bounds = Vec::with_capacity(index.len());
        for (((&k, s), kept), vars) in index.iter().zip(solved).zip(&kept).zip(&affected.parts) {
            let local = split.vars(k);
            let bound = match (s, kept) {
                (None, Some(bound)) => {
                    // The cell variables keep their values (the auxiliary ones no instance reads).
                    for &code in vars {
                        if let Some(v) = replay_var(&g.cells, &self.map, code) {
                            model[v] = self.parts.model[code as usize];
                        }
                    }
                    *bound
                }
                (None, None) => 0,
                (Some(s), _) => s.map_err(DeriveError::from)?.write(local, &mut model),
            };
            bounds.push(bound);
        }
        update.resolved = kept.iter().filter(|k| k.is_none()).count();

        // 4. The new components in, the old ones out, the instances judged on the new model.
        let mut refreshed: Vec<usize> = changed.to_vec();
        for &p in &affected.old {
            if let Some(part) = self.parts.remove(p) {
                refreshed.extend(part.vars.iter().map(|v| (v / 2) as usize));
            }
        }
        for &v in &affected.orphans {
            self.parts.model[v as usize] = fused_bit(&self.map, v);
            refreshed.push((v / 2) as usize);
        }
        let value = |l: rustsat::types::Lit| model[l.var().idx()] != l.is_neg();
        for (((vars, &k), lower_bound), fingerprint) in affected.parts.iter().zip(&index).zip(bounds).zip(fingerprints)
        {
            for &code in vars {
                if let Some(v) = var_of(code) {
                    self.parts.model[code as usize] = model[v];
                }
                refreshed.push((code / 2) as usize);
            }
            let all_vars = split.vars(k).len();
            self.parts.insert(Part {
                vars: vars.clone(),
                lower_bound,
                fingerprint,
                aux: (all_vars - vars.len()) as u32,
                hard: split.hard(k).len(),
                soft: split.soft(k).len(),
            });
        }
        for (n, (key, _, _)) in selected.iter().enumerate() {
            let holds = g.formulas.eval(g.instances[n].body, &value);
            let Some(Entry::Instance(i)) = self.ops.entries.get(key) else { continue };
            if i.holds == holds {
                continue;
            }
            let before = Entry::Instance(i.clone());
            if touched.insert(*key) && !whole {
                self.ops.count(&self.program, &self.levels, *key, &before, false);
            }
            if let Some(Entry::Instance(i)) = self.ops.entries.get_mut(key) {
                i.holds = holds;
            }
        }
        self.levels = levels;
        if whole {
            self.ops.recount(&self.program, &self.levels);
        } else {
            for key in &touched {
                if let Some(entry) = self.ops.entries.get(key).cloned() {
                    self.ops.count(&self.program, &self.levels, *key, &entry, true);
                }
            }
        }
        // The derived states of every cell the update may have moved.
        if whole {
            refreshed = all();
        } else {
            refreshed.sort_unstable();
            refreshed.dedup();
        }
        for i in refreshed {
            let fused = self.map.cells()[i];
            let state = if is_variable(&self.map, variable, i) {
                CellVars::state_of(self.parts.model[2 * i], self.parts.model[2 * i + 1])
            } else {
                fused
            };
            let c = self.map.cell_at(i);
            if *self.derived.get(c) != state {
                *self.derived.get_mut(c) = state;
                update.changed.push(c);
            }
        }
        Ok(update)
    }

    /// A program with region rules: the whole map derived again.
    fn rederive_whole(&mut self, fused_changed: usize) -> Result<Update, SessionError> {
        let evidence = self.evidence.clone().map(std::sync::Arc::new);
        let d = crate::derive::derive(&self.program, &self.map, &self.options.derive_options(evidence))?;
        let before = self.derived();
        let changed =
            (0..self.map.len()).map(|i| self.map.cell_at(i)).filter(|c| before.get(*c) != d.derived.get(*c)).collect();
        self.whole = Some(d);
        let reground = self.map.len() * self.program.rules.len();
        Ok(Update { changed, fused_changed, reground, resolved: 0, whole: true, seconds: 0.0 })
    }
}

/// The variable of the replay's numbering of a variable code (its cell is a variable there).
fn replay_var(cells: &CellVars, map: &CategoricalMap, code: VarCode) -> Option<usize> {
    let d = cells.dense_index(map, map.cell_at((code / 2) as usize))?;
    let v = if code % 2 == 1 { CellVars::occupied_var(d) } else { CellVars::empty_var(d) };
    Some(v.idx())
}

fn internal(problem: String) -> SessionError {
    DeriveError::Uncertified(Box::new(Uncertified { problem: format!("live re-derivation: {problem}") })).into()
}

/// What must be ground again to rebuild the components of the variables `vars`
/// as a whole grounding builds them: the anchors within reach `r` of their cells,
/// and the cells within reach of those (which get variables).
fn replay_area(map: &CategoricalMap, vars: impl Iterator<Item = VarCode>, r: u32) -> (Vec<usize>, Vec<usize>) {
    let mut cells: Vec<usize> = vars.map(|v| (v / 2) as usize).collect();
    cells.dedup();
    let anchors = dilate(map, cells, r);
    let near = dilate(map, anchors.iter().copied(), r);
    (anchors, near)
}

/// The cells within Chebyshev distance `r` of `cells` (linear indices), ascending.
fn dilate(map: &CategoricalMap, cells: impl IntoIterator<Item = usize>, r: u32) -> Vec<usize> {
    let (w, h) = (map.width() as i64, map.height() as i64);
    let r = i64::from(r);
    let mut marked = vec![false; map.len()];
    let mut out = Vec::new();
    for i in cells {
        let c = map.cell_at(i);
        let (x, y) = (i64::from(c.x), i64::from(c.y));
        for yy in (y - r).max(0)..=(y + r).min(h - 1) {
            for xx in (x - r).max(0)..=(x + r).min(w - 1) {
                let j = (yy * w + xx) as usize;
                if !marked[j] {
                    marked[j] = true;
                    out.push(j);
                }
            }
        }
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::rng::Rng;
    use crate::map::Grid;
    use rustsat::types::Lit;

    /// A component's local CNF: its variable count, hard clauses and softs over local variables, in order.
    fn local(
        split: &crate::solve::components::Partition,
        k: usize,
        cnf: &crate::cnf::WeightedCnf,
    ) -> (usize, Vec<Vec<Lit>>, Vec<(Lit, u64)>) {
        let hard =
            split.hard(k).iter().map(|&i| cnf.hard[i as usize].iter().map(|&l| split.localize(l)).collect()).collect();
        let soft =
            split.soft(k).iter().map(|&i| (split.localize(cnf.soft[i as usize].0), cnf.soft[i as usize].1)).collect();
        (split.vars(k).len(), hard, soft)
    }

    /// The claim the session rests on, checked directly: for every component of a
    /// whole-map lowering, grounding again only the ops within reach of its cells
    /// (in grounding order) and lowering only its instances gives the same local CNF,
    /// clause for clause and literal for literal.
    #[test]
    fn a_component_ground_again_alone_has_the_whole_lowerings_cnf() {
        let sets: [&[(&str, &str)]; 3] =
            [&[("wall_len", "3")], &[("wall_len", "5")], &[("wall_len", "4"), ("wall_ratio", "50%")]];
        let mut rng = Rng::new(18);
        let mut compared = 0;
        for round in 0..48 {
            let set: Vec<(String, String)> =
                sets[round % 3].iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
            let program = crate::check::analyse(crate::OFFICE_RULES, &set).expect("office").program;
            let r = program.reach().radius().expect("bounded");
            let (w, h) = (rng.range(6, 24) as u32, rng.range(5, 18) as u32);
            let cells = (0..w * h)
                .map(|_| match rng.range(0, 9) {
                    0..=3 => State::Empty,
                    4..=6 => State::Occupied,
                    7 => State::Unknown,
                    _ => State::Conflict,
                })
                .collect();
            let map = Grid::from_cells(w, h, cells).expect("shape");
            let Ok((g, cnf)) = crate::derive::compile(&program, &map, CardEncoding::default()) else { continue };
            let split = partition(cnf.n_vars, cnf.hard.iter().as_slice(), &cnf.soft);
            for k in 0..split.len() {
                let code = |v: u32| {
                    let (d, occupied) = CellVars::decode(rustsat::types::Var::new(v));
                    2 * map.index(g.cells.uncertain()[d as usize]) as u32 + u32::from(occupied)
                };
                let vars: Vec<VarCode> =
                    split.vars(k).iter().filter(|&&v| v < g.cells.n_vars()).map(|&v| code(v)).collect();
                let (anchors, near) = replay_area(&map, vars.iter().copied(), r);
                let part = replay::ground(&program, &map, None, &anchors, &near);
                let mut selected = Vec::new();
                for (key, at) in &part.ops {
                    if let AtCell::Instance(body, weight) = *at {
                        if let Body::Vars(read) = part.body(&map, body) {
                            if vars.binary_search(&read[0]).is_ok() {
                                selected.push((*key, body, weight));
                            }
                        }
                    }
                }
                let first = vars[0];
                let (pg, pcnf) =
                    replay::lower_selected(&program, &map, part, &selected, &g.levels, CardEncoding::default());
                let psplit = partition(pcnf.n_vars, pcnf.hard.iter().as_slice(), &pcnf.soft);
                let v = replay_var(&pg.cells, &map, first).expect("a variable");
                let pk = psplit.component_of(v as u32).expect("in a clause");
                assert_eq!(
                    local(&psplit, pk, &pcnf),
                    local(&split, k, &cnf),
                    "round {round}, component {k} of {w}×{h}"
                );
                compared += 1;
            }
        }
        assert!(compared > 600, "{compared} components compared");
    }
}
