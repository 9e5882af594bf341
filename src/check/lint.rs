//! Warnings about rules that are well-typed but cannot do anything.

use super::error::CheckWarning;
use super::Checker;
use crate::diag::Span;
use crate::ir::{Bound, Cmp, Expr, Family, Pattern, Pos, Rule, View};
use crate::map::StateSet;
use std::collections::BTreeSet;

impl Checker {
    /// Warns when the guard is false everywhere or the body false whatever the assumed states.
    /// Only top-level conjuncts are examined: there one impossible part sinks the whole.
    pub(super) fn lint_rule(&mut self, rule: &Rule, families: &[Option<Family>]) {
        let mut guard_parts = Vec::new();
        conjuncts(&rule.guard, &mut guard_parts);
        for part in guard_parts {
            if let Some((reason, span)) = self.impossible(part, families, Some(rule.scope)) {
                self.warnings.push(CheckWarning::NeverFires {
                    rule: rule.name.clone(),
                    reason,
                    span: span.unwrap_or(rule.span).into(),
                });
            }
        }
        let mut body_parts = Vec::new();
        conjuncts(&rule.body, &mut body_parts);
        for part in body_parts {
            if let Some((reason, span)) = self.impossible(part, families, None) {
                self.warnings.push(CheckWarning::NeverHolds {
                    rule: rule.name.clone(),
                    reason,
                    span: span.unwrap_or(rule.span).into(),
                });
            }
        }
    }

    /// Why `e` is false at every cell, if it is for a reason this lint knows.
    fn impossible(
        &self,
        e: &Expr,
        families: &[Option<Family>],
        guard_scope: Option<StateSet>,
    ) -> Option<(String, Option<Span>)> {
        match e {
            Expr::Bool(false) => Some(("it is `false`".into(), None)),
            Expr::Is { view: View::Fused, at: Pos::Here, states, span } => {
                let scope = guard_scope?;
                let common = StateSet::from_bits(scope.bits() & states.bits());
                common
                    .is_empty()
                    .then(|| (format!("it applies at `{scope}` cells but asks for `{states}`"), Some(*span)))
            }
            Expr::Count { over, cmp, bound, span, .. } => {
                let max = self.max_size(over, families);
                impossible_count(*cmp, *bound, max).map(|r| (r, Some(*span)))
            }
            _ => None,
        }
    }

    /// An upper bound on the number of cells of `p` at any instance (exact for
    /// the geometric patterns, which are only ever made smaller by the border).
    pub(super) fn max_size(&self, p: &Pattern, families: &[Option<Family>]) -> u64 {
        if let Some(offsets) = static_offsets(p) {
            return offsets.len() as u64;
        }
        match p {
            Pattern::Window(var) => match families.get(var.0 as usize) {
                Some(Some(f)) => self.window_size(f),
                _ => u64::MAX,
            },
            Pattern::Group(var, g) => match families.get(var.0 as usize) {
                Some(Some(Family::Placements { stencil, .. })) => self
                    .stencils
                    .get(stencil.0 as usize)
                    .and_then(|s| s.groups.get(g.0 as usize))
                    .map_or(u64::MAX, |g| g.cells.len() as u64),
                _ => u64::MAX,
            },
            Pattern::Except(a, b) => {
                let max = self.max_size(a, families);
                // Every window holds the instance's cell, so removing `here` removes one.
                if matches!(**b, Pattern::Here) && matches!(**a, Pattern::Window(_)) {
                    max.saturating_sub(1)
                } else {
                    max
                }
            }
            Pattern::Around(p, _) => self.max_size(p, families),
            _ => u64::MAX,
        }
    }

    fn window_size(&self, f: &Family) -> u64 {
        match f {
            Family::Lines { longest, .. } => u64::from(*longest),
            Family::Rects { w, h, .. } => u64::from(*w) * u64::from(*h),
            Family::Placements { stencil, .. } => self
                .stencils
                .get(stencil.0 as usize)
                .map_or(u64::MAX, |s| s.groups.iter().map(|g| g.cells.len() as u64).sum()),
        }
    }
}

/// The top-level conjuncts of `e`.
fn conjuncts<'e>(e: &'e Expr, out: &mut Vec<&'e Expr>) {
    match e {
        Expr::And(parts) => parts.iter().for_each(|p| conjuncts(p, out)),
        other => out.push(other),
    }
}

/// Why `count CMP bound` fails for every count between 0 and `max`.
fn impossible_count(cmp: Cmp, bound: Bound, max: u64) -> Option<String> {
    match bound {
        Bound::Count(k) => match cmp {
            Cmp::Ge | Cmp::Eq if k > max => Some(format!("the count needs {k} cells of a pattern of at most {max}")),
            Cmp::Gt if k >= max => Some(format!("the count needs more than {k} cells of a pattern of at most {max}")),
            Cmp::Lt if k == 0 => Some("no count is below 0".into()),
            _ => None,
        },
        Bound::Fraction(r) => match cmp {
            Cmp::Gt if r.num >= r.den => Some("no count is above 100% of its pattern".into()),
            Cmp::Lt if r.num == 0 => Some("no count is below 0%".into()),
            _ => None,
        },
    }
}

/// The offsets of a pattern that does not depend on a window, relative to the cell.
fn static_offsets(p: &Pattern) -> Option<BTreeSet<(i32, i32)>> {
    let square = |r: i32, keep: &dyn Fn(i32, i32) -> bool| -> BTreeSet<(i32, i32)> {
        (-r..=r)
            .flat_map(|dx| (-r..=r).map(move |dy| (dx, dy)))
            .filter(|&(dx, dy)| (dx, dy) != (0, 0) && keep(dx, dy))
            .collect()
    };
    match p {
        Pattern::Here => Some(BTreeSet::from([(0, 0)])),
        Pattern::Moore(r) => Some(square(*r as i32, &|_, _| true)),
        Pattern::VonNeumann(r) => {
            let r = *r as i32;
            Some(square(r, &|dx, dy| dx.abs() + dy.abs() <= r))
        }
        Pattern::Rect { w, h, dx, dy } => {
            Some((0..*w as i32).flat_map(|x| (0..*h as i32).map(move |y| (dx + x, dy + y))).collect())
        }
        Pattern::Except(a, b) => {
            let a = static_offsets(a)?;
            let b = static_offsets(b)?;
            Some(a.difference(&b).copied().collect())
        }
        Pattern::Around(p, pos) => match pos.split() {
            (crate::ir::Anchor::Here, dx, dy) => {
                Some(static_offsets(p)?.into_iter().map(|(x, y)| (x + dx, y + dy)).collect())
            }
            _ => None,
        },
        Pattern::Window(_) | Pattern::Group(..) | Pattern::Region(_) | Pattern::Border(_) => None,
    }
}
