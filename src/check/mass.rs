//! Mass tests: `mass(P, S)`, `belief(P, S)`, `plausibility(P, S)` against a ratio.

use super::error::CheckError;
use super::scope::RuleScope;
use super::types::Type;
use super::Checker;
use crate::ast::{self, MassKind, Operand};
use crate::diag::Span;
use crate::ir::{Bound, Cmp, Expr};
use crate::map::evidence::MassOf;
use crate::map::{State, StateSet};

impl Checker {
    /// A mass test over the fused masses (a constant at grounding, like `fused(...)`).
    pub(super) fn mass_test(
        &mut self,
        sc: &mut RuleScope,
        span: Span,
        (kind, at, state): (&crate::diag::Spanned<MassKind>, &ast::Position, &ast::Ident),
        cmp: Cmp,
        bound: &Operand,
    ) -> Option<Expr> {
        let pos = self.position(sc, at);
        let states = self.states(&crate::diag::Spanned::new(ast::StatesKind::Word(state.clone()), state.span));
        let ratio = match self.bound(bound)? {
            Bound::Fraction(r) => Some(r),
            Bound::Count(_) => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Type::Ratio.into(),
                    found: Type::Int.into(),
                    span: bound_span(bound).into(),
                    help: Some("masses are compared with ratios: `30%`, `3/10`, `0.3` or a `ratio` parameter".into()),
                });
                None
            }
        };
        let single = states.and_then(|set| match State::ALL.into_iter().find(|s| StateSet::single(*s) == set) {
            Some(s) => Some(s),
            None => {
                self.errors.push(not_one_state(state, "a single state: `empty`, `occupied`, `unknown` or `conflict`"));
                None
            }
        });
        let of = match (kind.node, single?) {
            (MassKind::Mass, s) => MassOf::Mass(s),
            (MassKind::Belief, s @ (State::Empty | State::Occupied)) => MassOf::Belief(s),
            (MassKind::Plausibility, s @ (State::Empty | State::Occupied)) => MassOf::Plausibility(s),
            (_, _) => {
                self.errors.push(CheckError::Misplaced {
                    what: format!("`{}` is of `empty` or `occupied`", kind.node.name()),
                    span: state.span.into(),
                    label: "neither empty nor occupied".into(),
                    help: "`mass(P, unknown)` and `mass(P, conflict)` read m(Θ) and m(∅)".into(),
                });
                return None;
            }
        };
        Some(Expr::Mass { at: pos?, of, cmp, bound: ratio?, span })
    }
}

fn not_one_state(state: &ast::Ident, help: &str) -> CheckError {
    CheckError::TypeMismatch {
        expected: Type::State.into(),
        found: Type::States.into(),
        span: state.span.into(),
        help: Some(help.into()),
    }
}

fn bound_span(bound: &Operand) -> Span {
    match bound {
        Operand::Literal(l) => l.span,
        Operand::Name(n) => n.span,
        Operand::Expr(e) => e.span,
    }
}
