//! Expressions of a rule, at one cell, to ground formulas.
//!
//! Every condition on the fused map is decided here, at compile time: it
//! becomes a constant and folds away, so guards end as `true`/`false` and
//! bodies keep only the parts that depend on assumed states.

use super::cells::CellVars;
use super::formula::{Formulas, NodeId};
use super::patterns::{family_windows, pattern_cells, Env};
use crate::check::ir::{Bound, Cmp, Expr, Pos, Program, View};
use crate::map::{CategoricalMap, Cell, StateSet};

pub struct Evaluator<'a> {
    pub program: &'a Program,
    pub map: &'a CategoricalMap,
    pub vars: &'a CellVars,
}

impl Evaluator<'_> {
    fn pos(&self, env: &Env, p: Pos) -> Cell {
        match p {
            Pos::Here => env.here,
            Pos::Var(v) => env.cell(v),
        }
    }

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
            Expr::Is {
                view, at, states, ..
            } => {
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
            Expr::Count {
                var,
                over,
                cond,
                cmp,
                bound,
                ..
            } => {
                let cells = pattern_cells(self.program, self.map, env, over);
                let k = cells.len() as u64;
                let children = self.each_cell(f, env, *var, &cells, cond);
                count_compare(f, children, *cmp, *bound, k)
            }
            Expr::All {
                var, over, cond, ..
            } => {
                let cells = pattern_cells(self.program, self.map, env, over);
                let children = self.each_cell(f, env, *var, &cells, cond);
                f.and(children)
            }
            Expr::Any {
                var, over, cond, ..
            } => {
                let cells = pattern_cells(self.program, self.map, env, over);
                let children = self.each_cell(f, env, *var, &cells, cond);
                f.or(children)
            }
            Expr::Some {
                var, over, cond, ..
            } => {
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

    fn each_cell(
        &self,
        f: &mut Formulas,
        env: &mut Env,
        var: crate::check::ir::VarId,
        cells: &[Cell],
        cond: &Expr,
    ) -> Vec<NodeId> {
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

/// `count(children) CMP bound`, exactly over the rationals; a fraction bound
/// is that fraction of `k`, the pattern's in-grid size.
pub fn count_compare(
    f: &mut Formulas,
    children: Vec<NodeId>,
    cmp: Cmp,
    bound: Bound,
    k: u64,
) -> NodeId {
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
