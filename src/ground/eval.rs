//! Expressions of a rule, at one cell, to ground formulas.
//!
//! Every condition on the fused map is decided here, at compile time: it
//! becomes a constant and folds away, so guards end as `true`/`false` and
//! bodies keep only the parts that depend on assumed states.

use super::cells::CellVars;
use super::formula::{Formulas, NodeId};
use super::line_counts::LineCounts;
use super::patterns::{family_windows, pattern_cells, Env, Window};
use crate::ir::{Bound, Cmp, Expr, Pattern, Pos, Program, VarId, View};
use crate::map::{CategoricalMap, Cell, StateSet};

/// Grounds rule expressions at one cell into [`Formulas`], deciding every fused-map condition on the spot.
pub struct Evaluator<'a> {
    /// The checked program (stencils, parameters) the expressions belong to.
    pub program: &'a Program,
    /// The fused map Y.
    pub map: &'a CategoricalMap,
    /// The CNF variables of the uncertain cells of `map`.
    pub vars: &'a CellVars,
    /// Cumulative fused-state counts along lines, for constant-time counts over line windows.
    pub lines: LineCounts<'a>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator over `map`; the line-count tables are built lazily, on first use.
    pub fn new(program: &'a Program, map: &'a CategoricalMap, vars: &'a CellVars) -> Evaluator<'a> {
        Evaluator { program, map, vars, lines: LineCounts::new(map) }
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

    fn pos(&self, env: &Env, p: Pos) -> Cell {
        match p {
            Pos::Here => env.here,
            Pos::Var(v) => env.cell(v),
            Pos::First(v) => env.line_end(v, false),
            Pos::Last(v) => env.line_end(v, true),
        }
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
            Expr::Is { view, at, states, .. } => {
                let c = self.pos(env, *at);
                match view {
                    View::Fused => f.constant(states.contains(*self.map.get(c))),
                    View::Assumed => self.vars.is_in(f, self.map, c, *states),
                }
            }
            Expr::IsFused { at, of, .. } => {
                let target = StateSet::single(*self.map.get(self.pos(env, *of)));
                self.vars.is_in(f, self.map, self.pos(env, *at), target)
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
            Expr::Is { at, states, .. } => states.contains(*self.map.get(self.pos(env, *at))),
            Expr::IsFused { at, of, .. } => self.map.get(self.pos(env, *at)) == self.map.get(self.pos(env, *of)),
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
