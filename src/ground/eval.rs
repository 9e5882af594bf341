//! Expressions of a rule, at one cell, to ground formulas.
//!
//! Every condition on the fused map is decided here, at compile time: it
//! becomes a constant and folds away, so guards end as `true`/`false` and
//! bodies keep only the parts that depend on assumed states.

use super::cells::CellVars;
use super::formula::{Formulas, NodeId};
use super::line_counts::LineCounts;
use super::patterns::{family_windows, pattern_cells, Env, Window};
use crate::ir::{Bound, Cmp, Expr, IntExpr, IntOp, MassBound, Pattern, Pos, Program, VarId, View};
use crate::map::evidence::{units_at, units_or_vacuous, Evidence, MassOf, UNITS};
use crate::map::{CategoricalMap, Cell, StateSet};

/// Grounds rule expressions at one cell into [`Formulas`], deciding every fused-map condition on the spot.
pub struct Evaluator<'a> {
    /// The checked program (stencils, parameters) the expressions belong to.
    pub program: &'a Program,
    /// The fused map Y.
    pub map: &'a CategoricalMap,
    /// The CNF variables of the uncertain cells of `map`.
    pub vars: &'a CellVars,
    /// The fused masses, if the map came with any (else a cell's mass is all on its state).
    pub evidence: Option<&'a Evidence>,
    /// Cumulative fused-state counts along lines, for constant-time counts over line windows.
    pub lines: LineCounts<'a>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator over `map`; the line-count tables are built lazily, on first use.
    pub fn new(program: &'a Program, map: &'a CategoricalMap, vars: &'a CellVars) -> Evaluator<'a> {
        Evaluator { program, map, vars, evidence: None, lines: LineCounts::new(map) }
    }

    /// `count(var in w [except here]: fused(var) is S)` over a line window, in constant time.
    fn line_count(&self, env: &Env, var: VarId, over: &Pattern, cond: &Expr) -> Option<(u64, u64)> {
        let (window, except_here) = match over {
            Pattern::Window(w) => (*w, false),
            Pattern::Except(a, b) => match (&**a, &**b) {
                (Pattern::Window(w), Pattern::Here) => (*w, true),
                _ => return None,
            },
            _ => return None,
        };
        let states = match cond {
            Expr::Is { view: View::Fused, at: Pos::Var(v), states, .. } if *v == var => *states,
            _ => return None,
        };
        let Some(Window::Line { x, y, sx, sy, len }) = env.windows[window.0 as usize] else { return None };
        let mut hits = self.lines.count(x, y, sx, sy, len, states) as u64;
        let mut k = len as u64;
        let (hx, hy) = (env.here.x as i64, env.here.y as i64);
        let on_line = (0..len as i64).any(|i| x + i * sx == hx && y + i * sy == hy);
        if except_here && on_line {
            k -= 1;
            hits -= states.contains(*self.map.get(env.here)) as u64;
        }
        Some((hits, k))
    }

    /// The cell at a position; `None` off the grid, where a cell has no state.
    fn pos(&self, env: &Env, p: Pos) -> Option<Cell> {
        env.at(self.map, p)
    }

    /// Whether the fused masses at `p` pass the test (false off the grid).
    fn mass_holds(&self, env: &Env, p: Pos, of: MassOf, cmp: Cmp, bound: MassBound) -> bool {
        let rhs = |q: Pos| self.pos(env, q);
        self.pos(env, p).is_some_and(|c| mass_test(self.evidence, self.map, (c, of), cmp, bound, rhs))
    }

    /// Whether the fused state at `p` is in `states` (false off the grid).
    fn fused_in(&self, env: &Env, p: Pos, states: StateSet) -> bool {
        self.pos(env, p).is_some_and(|c| states.contains(*self.map.get(c)))
    }

    /// The ground formula of `e` under `env`, constants folded; an `and`/`or`/`some` stops at its first absorbing child.
    pub fn expr(&self, f: &mut Formulas, env: &mut Env, e: &Expr) -> NodeId {
        match e {
            Expr::Bool(b) => f.constant(*b),
            Expr::Not(inner) => {
                let n = self.expr(f, env, inner);
                f.not(n)
            }
            Expr::And(es) => {
                let mut children = Vec::with_capacity(es.len());
                for e in es {
                    let n = self.expr(f, env, e);
                    if n == NodeId::FALSE {
                        return n;
                    }
                    children.push(n);
                }
                f.and(children)
            }
            Expr::Or(es) => {
                let mut children = Vec::with_capacity(es.len());
                for e in es {
                    let n = self.expr(f, env, e);
                    if n == NodeId::TRUE {
                        return n;
                    }
                    children.push(n);
                }
                f.or(children)
            }
            Expr::Is { view, at, states, .. } => match (view, self.pos(env, *at)) {
                (View::Fused, _) => f.constant(self.fused_in(env, *at, *states)),
                (View::Assumed, Some(c)) => self.vars.is_in(f, self.map, c, *states),
                (View::Assumed, None) => NodeId::FALSE,
            },
            Expr::Mass { at, of, cmp, bound, .. } => f.constant(self.mass_holds(env, *at, *of, *cmp, *bound)),
            Expr::IsFused { at, of, .. } => match (self.pos(env, *at), self.pos(env, *of)) {
                (Some(at), Some(of)) => self.vars.is_in(f, self.map, at, StateSet::single(*self.map.get(of))),
                _ => NodeId::FALSE,
            },
            Expr::Compare { lhs, cmp, rhs, .. } => {
                let mut difference = self.linear(f, env, lhs);
                difference.subtract(self.linear(f, env, rhs));
                difference.compare(f, *cmp)
            }
            Expr::Count { var, over, cond, cmp, bound, .. } => {
                let cells = pattern_cells(self.program, self.map, env, over);
                let k = cells.len() as u64;
                let children = self.each_cell(f, env, *var, &cells, cond);
                count_compare(f, children, *cmp, *bound, k)
            }
            Expr::All { var, over, cond, .. } => {
                let cells = pattern_cells(self.program, self.map, env, over);
                let children = self.each_cell(f, env, *var, &cells, cond);
                f.and(children)
            }
            Expr::Any { var, over, cond, .. } => {
                let cells = pattern_cells(self.program, self.map, env, over);
                let children = self.each_cell(f, env, *var, &cells, cond);
                f.or(children)
            }
            Expr::Some { var, over, cond, .. } => {
                let windows = family_windows(self.program, self.map, env.here, over);
                let saved = env.windows[var.0 as usize].take();
                let mut children = Vec::with_capacity(windows.len());
                for w in windows {
                    env.windows[var.0 as usize] = Some(w);
                    let n = self.expr(f, env, cond);
                    children.push(n);
                    if n == NodeId::TRUE {
                        break;
                    }
                }
                env.windows[var.0 as usize] = saved;
                f.or(children)
            }
        }
    }

    /// Decides an expression that reads only the fused map (a guard) without
    /// building formulas.
    pub fn decide(&self, env: &mut Env, e: &Expr) -> bool {
        match e {
            Expr::Bool(b) => *b,
            Expr::Not(inner) => !self.decide(env, inner),
            Expr::And(es) => es.iter().all(|e| self.decide(env, e)),
            Expr::Or(es) => es.iter().any(|e| self.decide(env, e)),
            Expr::Is { at, states, .. } => self.fused_in(env, *at, *states),
            Expr::Mass { at, of, cmp, bound, .. } => self.mass_holds(env, *at, *of, *cmp, *bound),
            Expr::IsFused { at, of, .. } => match (self.pos(env, *at), self.pos(env, *of)) {
                (Some(at), Some(of)) => self.map.get(at) == self.map.get(of),
                _ => false,
            },
            Expr::Compare { lhs, cmp, rhs, .. } => {
                let (a, b) = (self.value(env, lhs), self.value(env, rhs));
                holds(a - b, *cmp)
            }
            Expr::Count { var, over, cond, cmp, bound, .. } => {
                if let Some((hits, k)) = self.line_count(env, *var, over, cond) {
                    return compare(hits, *cmp, *bound, k);
                }
                let cells = pattern_cells(self.program, self.map, env, over);
                let k = cells.len() as u64;
                let hits = self.count_cells(env, *var, &cells, cond);
                compare(hits, *cmp, *bound, k)
            }
            Expr::All { var, over, cond, .. } => {
                let cells = pattern_cells(self.program, self.map, env, over);
                self.count_cells(env, *var, &cells, cond) == cells.len() as u64
            }
            Expr::Any { var, over, cond, .. } => {
                let cells = pattern_cells(self.program, self.map, env, over);
                self.count_cells(env, *var, &cells, cond) > 0
            }
            Expr::Some { var, over, cond, .. } => {
                let slot = var.0 as usize;
                let saved = env.windows[slot].take();
                let mut found = false;
                for w in family_windows(self.program, self.map, env.here, over) {
                    env.windows[slot] = Some(w);
                    if self.decide(env, cond) {
                        found = true;
                        break;
                    }
                }
                env.windows[slot] = saved;
                found
            }
        }
    }

    /// The value of integer arithmetic whose counts read only the fused map.
    pub fn value(&self, env: &mut Env, e: &IntExpr) -> i128 {
        match e {
            IntExpr::Const(c) => i128::from(*c),
            IntExpr::Size(v) => size_of(self.program, self.map, env, *v),
            IntExpr::Mass { at, of } => i128::from(units_or_vacuous(self.evidence, self.map, self.pos(env, *at), *of)),
            IntExpr::Count { var, over, cond } => {
                if let Some((hits, _)) = self.line_count(env, *var, over, cond) {
                    return i128::from(hits);
                }
                let cells = pattern_cells(self.program, self.map, env, over);
                i128::from(self.count_cells(env, *var, &cells, cond))
            }
            IntExpr::Neg(inner) => -self.value(env, inner),
            IntExpr::Binary { op, lhs, rhs } => {
                let (a, b) = (self.value(env, lhs), self.value(env, rhs));
                apply(*op, a, b)
            }
        }
    }

    /// Integer arithmetic over counts as a linear form over ground formulas.
    fn linear(&self, f: &mut Formulas, env: &mut Env, e: &IntExpr) -> Linear {
        match e {
            IntExpr::Count { var, over, cond } => {
                let cells = pattern_cells(self.program, self.map, env, over);
                let children = self.each_cell(f, env, *var, &cells, cond);
                Linear { constant: 0, terms: children.into_iter().map(|c| (1, c)).collect() }
            }
            IntExpr::Neg(inner) => {
                let mut l = self.linear(f, env, inner);
                l.scale(-1);
                l
            }
            IntExpr::Binary { op: IntOp::Add, lhs, rhs } => {
                let mut l = self.linear(f, env, lhs);
                l.add(self.linear(f, env, rhs));
                l
            }
            IntExpr::Binary { op: IntOp::Sub, lhs, rhs } => {
                let mut l = self.linear(f, env, lhs);
                l.subtract(self.linear(f, env, rhs));
                l
            }
            // The checker leaves a constant on one side of every product.
            IntExpr::Binary { op: IntOp::Mul, lhs, rhs } => {
                let (scale, other) = match (&**lhs, &**rhs) {
                    (IntExpr::Const(c), other) | (other, IntExpr::Const(c)) => (i128::from(*c), other),
                    _ => (self.value(env, lhs), &**rhs),
                };
                let mut l = self.linear(f, env, other);
                l.scale(scale);
                l
            }
            // Sizes, masses, constants and divisions hold no assumed state.
            IntExpr::Const(_) | IntExpr::Size(_) | IntExpr::Mass { .. } | IntExpr::Binary { op: IntOp::Div, .. } => {
                Linear { constant: self.value(env, e), terms: Vec::new() }
            }
        }
    }

    fn count_cells(&self, env: &mut Env, var: VarId, cells: &[Cell], cond: &Expr) -> u64 {
        let slot = var.0 as usize;
        let saved = env.cells[slot];
        let mut hits = 0;
        for c in cells {
            env.cells[slot] = Some(*c);
            hits += self.decide(env, cond) as u64;
        }
        env.cells[slot] = saved;
        hits
    }

    fn each_cell(&self, f: &mut Formulas, env: &mut Env, var: VarId, cells: &[Cell], cond: &Expr) -> Vec<NodeId> {
        let saved = env.cells[var.0 as usize];
        let children = cells
            .iter()
            .map(|c| {
                env.cells[var.0 as usize] = Some(*c);
                self.expr(f, env, cond)
            })
            .collect();
        env.cells[var.0 as usize] = saved;
        children
    }
}

/// The cells of the region or window bound to `v`.
pub fn size_of(program: &Program, map: &CategoricalMap, env: &Env, v: VarId) -> i128 {
    if let Some(r) = &env.region {
        if env.windows[v.0 as usize].is_none() {
            return r.cells.len() as i128;
        }
    }
    pattern_cells(program, map, env, &Pattern::Window(v)).len() as i128
}

/// `a op b` in 128 bits; the checker's limits keep every value far inside
/// them, and divisors are non-zero constants (a zero one gives 0, never a panic).
pub fn apply(op: IntOp, a: i128, b: i128) -> i128 {
    match op {
        IntOp::Add => a.saturating_add(b),
        IntOp::Sub => a.saturating_sub(b),
        IntOp::Mul => a.saturating_mul(b),
        IntOp::Div => a.checked_div(b).unwrap_or(0),
    }
}

/// `value CMP 0`.
pub fn holds(value: i128, cmp: Cmp) -> bool {
    match cmp {
        Cmp::Ge => value >= 0,
        Cmp::Gt => value > 0,
        Cmp::Le => value <= 0,
        Cmp::Lt => value < 0,
        Cmp::Eq => value == 0,
        Cmp::Ne => value != 0,
    }
}

/// `constant + Σ coefficient · child` over ground formulas (children 0 or 1).
#[derive(Clone, Debug, Default)]
pub struct Linear {
    /// The part known at grounding.
    pub constant: i128,
    /// The formulas counted, each with its multiple.
    pub terms: Vec<(i128, NodeId)>,
}

impl Linear {
    fn scale(&mut self, k: i128) {
        self.constant = self.constant.saturating_mul(k);
        for (c, _) in &mut self.terms {
            *c = c.saturating_mul(k);
        }
    }

    fn add(&mut self, other: Linear) {
        self.constant = self.constant.saturating_add(other.constant);
        self.terms.extend(other.terms);
    }

    fn subtract(&mut self, mut other: Linear) {
        other.scale(-1);
        self.add(other);
    }

    /// `self ≥ k` as one cardinality node: a child with a negative multiple
    /// −a becomes its negation taken a times (−a·x = a·¬x − a), multiples are
    /// divided by their gcd, and each child is repeated its multiple times.
    fn at_least(&self, f: &mut Formulas, k: i128) -> NodeId {
        let mut threshold = k.saturating_sub(self.constant);
        let mut weighted: Vec<(u64, NodeId)> = Vec::with_capacity(self.terms.len());
        for &(c, node) in &self.terms {
            match c.cmp(&0) {
                std::cmp::Ordering::Equal => {}
                std::cmp::Ordering::Greater => weighted.push((c as u64, node)),
                std::cmp::Ordering::Less => {
                    threshold = threshold.saturating_add(-c);
                    let negated = f.not(node);
                    weighted.push(((-c) as u64, negated));
                }
            }
        }
        let g = weighted.iter().fold(0u64, |g, &(c, _)| gcd(g, c)).max(1);
        let total: i128 = weighted.iter().map(|&(c, _)| i128::from(c / g)).sum();
        // ⌈threshold / g⌉ for the reduced multiples.
        let threshold = threshold.div_euclid(i128::from(g)) + i128::from(threshold.rem_euclid(i128::from(g)) != 0);
        if threshold <= 0 {
            return NodeId::TRUE;
        }
        if threshold > total {
            return NodeId::FALSE;
        }
        let children = weighted.into_iter().flat_map(|(c, node)| std::iter::repeat_n(node, (c / g) as usize));
        f.at_least(threshold as i64, children)
    }

    /// `self CMP 0`.
    fn compare(&self, f: &mut Formulas, cmp: Cmp) -> NodeId {
        let mut negated = self.clone();
        negated.scale(-1);
        match cmp {
            Cmp::Ge => self.at_least(f, 0),
            Cmp::Gt => self.at_least(f, 1),
            Cmp::Le => negated.at_least(f, 0),
            Cmp::Lt => negated.at_least(f, 1),
            Cmp::Eq | Cmp::Ne => {
                let (lo, hi) = (self.at_least(f, 0), negated.at_least(f, 0));
                let eq = f.and([lo, hi]);
                if cmp == Cmp::Eq {
                    eq
                } else {
                    f.not(eq)
                }
            }
        }
    }
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// `hits CMP bound` for a count over `k` cells, exactly over the rationals.
pub fn compare(hits: u64, cmp: Cmp, bound: Bound, k: u64) -> bool {
    // Compare hits·den with num·k, so that fractions are exact.
    let (lhs, rhs) = match bound {
        Bound::Count(b) => (hits as u128, b as u128),
        Bound::Fraction(r) => (hits as u128 * r.den as u128, r.num as u128 * k as u128),
    };
    match cmp {
        Cmp::Ge => lhs >= rhs,
        Cmp::Gt => lhs > rhs,
        Cmp::Le => lhs <= rhs,
        Cmp::Lt => lhs < rhs,
        Cmp::Eq => lhs == rhs,
        Cmp::Ne => lhs != rhs,
    }
}

/// `count(children) CMP bound`, exactly over the rationals; a fraction bound
/// is that fraction of `k`, the pattern's in-grid size.
pub fn count_compare(f: &mut Formulas, children: Vec<NodeId>, cmp: Cmp, bound: Bound, k: u64) -> NodeId {
    let (floor, ceil) = match bound {
        Bound::Count(b) => (b as i64, b as i64),
        Bound::Fraction(r) => (r.floor_of(k) as i64, r.ceil_of(k) as i64),
    };
    let integral = floor == ceil;
    match cmp {
        Cmp::Ge => f.at_least(ceil, children),
        Cmp::Gt => f.at_least(floor + 1, children),
        Cmp::Le => f.at_most(floor, children),
        Cmp::Lt => f.at_most(ceil - 1, children),
        Cmp::Eq | Cmp::Ne => {
            let eq = if integral {
                let lo = f.at_least(ceil, children.clone());
                let hi = f.at_most(floor, children);
                f.and([lo, hi])
            } else {
                NodeId::FALSE
            };
            if cmp == Cmp::Eq {
                eq
            } else {
                f.not(eq)
            }
        }
    }
}

/// A mass test at a cell: the quantised mass (units of 1/10000) against an
/// exact ratio, compared in integers as a count of 10000 "cells" would be, or
/// against another cell's quantised mass (`cell_of` places the other position;
/// off the grid the test is false).
pub fn mass_test(
    evidence: Option<&Evidence>,
    fused: &CategoricalMap,
    (c, of): (Cell, MassOf),
    cmp: Cmp,
    bound: MassBound,
    cell_of: impl Fn(Pos) -> Option<Cell>,
) -> bool {
    let units = units_at(evidence, fused, c, of);
    match bound {
        MassBound::Ratio(r) => compare(u64::from(units), cmp, Bound::Fraction(r), u64::from(UNITS)),
        MassBound::Mass(q, other) => {
            cell_of(q).is_some_and(|d| holds(i128::from(units) - i128::from(units_at(evidence, fused, d, other)), cmp))
        }
    }
}
