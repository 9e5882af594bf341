//! `revise STATE weight W`: fixed cells that rules may change, at a price.

use super::error::{CheckError, CheckWarning};
use super::Checker;
use crate::ast;
use crate::ir::{Expr, Pos, Revision, View};
use crate::map::{State, StateSet};

impl Checker {
    /// Checks the keeping rule the parser built for a `revise` declaration
    /// and marks its state revisable.
    pub(super) fn check_revise(&mut self, r: &ast::Rule) {
        let Some(at) = &r.at else { return };
        let Some(set) = self.states(at) else { return };
        let Some(state) = [State::Empty, State::Occupied].into_iter().find(|s| StateSet::single(*s) == set) else {
            self.errors.push(CheckError::Misplaced {
                what: "only `empty` and `occupied` cells are revised".into(),
                span: at.span.into(),
                label: "not a fixed state".into(),
                help: "unknown and conflict cells are variables already; write `revise empty` or `revise occupied`"
                    .into(),
            });
            return;
        };
        if let Some(first) = self.revisions.iter().find(|v| v.state == state) {
            self.errors.push(CheckError::DuplicateName {
                kind: "revision",
                name: state.to_string(),
                span: at.span.into(),
                first: first.span.into(),
                help: "keep one `revise` per state: its weight is what keeping a fused cell of that state is worth",
            });
            return;
        }
        let before = self.rules.len();
        self.check_rule(r);
        if self.rules.len() > before {
            self.revisions.push(Revision { state, rule: before, span: r.span });
        }
    }
}

impl Checker {
    /// Warns about rules whose body is false at their fixed cells that no
    /// `revise` makes variables (run once every declaration is checked: a
    /// `revise` may come after the rule).
    pub(super) fn lint_fixed_cells(&mut self) {
        let revised: Vec<State> = self.revisions.iter().map(|r| r.state).collect();
        for (i, rule) in self.rules.iter().enumerate() {
            if self.revisions.iter().any(|r| r.rule == i) {
                continue;
            }
            let never: Vec<State> = [State::Empty, State::Occupied]
                .into_iter()
                .filter(|s| rule.scope.contains(*s) && !revised.contains(s))
                .filter(|s| at_own_cell(&rule.body, *s) == Some(false))
                .collect();
            if never.is_empty() {
                continue;
            }
            let names: Vec<String> = never.iter().map(|s| s.to_string()).collect();
            let declarations: Vec<String> = names.iter().map(|s| format!("`revise {s} weight W`")).collect();
            self.warnings.push(CheckWarning::FixedNeverChange {
                rule: rule.name.clone(),
                states: names.join(" and "),
                help: format!(
                    "to let rules change such cells at a price, declare {}; or narrow `at`",
                    declarations.join(" and ")
                ),
                span: rule.span.into(),
            });
        }
    }
}

/// The body's truth at an instance whose own cell is fixed as `s` (fused and
/// assumed alike), when that alone decides it; `None` when other cells matter.
fn at_own_cell(e: &Expr, s: State) -> Option<bool> {
    match e {
        Expr::Bool(b) => Some(*b),
        Expr::Is { at: Pos::Here, states, view: View::Fused | View::Assumed, .. } => Some(states.contains(s)),
        Expr::IsFused { at: Pos::Here, of: Pos::Here, .. } => Some(true),
        Expr::Not(inner) => at_own_cell(inner, s).map(|b| !b),
        Expr::And(es) => kleene(es, s, false),
        Expr::Or(es) => kleene(es, s, true),
        _ => None,
    }
}

/// Three-valued `and` (`absorbing` false) or `or` (`absorbing` true) of the parts' [`at_own_cell`].
fn kleene(es: &[Expr], s: State, absorbing: bool) -> Option<bool> {
    let parts: Vec<Option<bool>> = es.iter().map(|e| at_own_cell(e, s)).collect();
    if parts.contains(&Some(absorbing)) {
        Some(absorbing)
    } else {
        parts.iter().all(|p| *p == Some(!absorbing)).then_some(!absorbing)
    }
}
