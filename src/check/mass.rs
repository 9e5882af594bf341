//! Mass tests: `mass(P, S)`, `belief(P, S)`, `plausibility(P, S)` against a
//! ratio or another mass.

use super::compare::{Place, Varies};
use super::error::CheckError;
use super::scope::RuleScope;
use super::types::Type;
use super::Checker;
use crate::ast::{self, MassKind, MassRef, MassRhs, Operand};
use crate::diag::Span;
use crate::ir::{Anchor, Bound, Cmp, Expr, IntExpr, MassBound, Pos};
use crate::map::evidence::MassOf;
use crate::map::{State, StateSet};

impl Checker {
    /// A mass test over the fused masses (a constant at grounding, like `fused(...)`).
    pub(super) fn mass_test(
        &mut self,
        sc: &mut RuleScope,
        span: Span,
        lhs: &MassRef,
        cmp: Cmp,
        rhs: &MassRhs,
    ) -> Option<Expr> {
        let left = self.mass_ref(sc, lhs);
        let bound = match rhs {
            MassRhs::Mass(other) => self.mass_ref(sc, other).map(|(q, of)| MassBound::Mass(q, of)),
            MassRhs::Bound(bound) => match self.bound(bound) {
                Some(Bound::Fraction(r)) => Some(MassBound::Ratio(r)),
                Some(Bound::Count(_)) => {
                    self.errors.push(CheckError::TypeMismatch {
                        expected: Type::Ratio.into(),
                        found: Type::Int.into(),
                        span: bound_span(bound).into(),
                        help: Some(
                            "masses are compared with ratios (`30%`, `3/10`, `0.3`, a `ratio` parameter) or with \
                             another mass"
                                .into(),
                        ),
                    });
                    None
                }
                None => None,
            },
        };
        let (at, of) = left?;
        Some(Expr::Mass { at, of, cmp, bound: bound?, span })
    }

    /// A mass in a weight: at `here` or a cell shifted from it, so that it has
    /// one value per instance (never in a comparison: that is a mass test).
    pub(super) fn weight_mass(
        &mut self,
        sc: &mut RuleScope,
        r: &MassRef,
        span: Span,
        place: Place,
    ) -> Option<(IntExpr, Varies)> {
        if place != Place::Weight {
            self.errors.push(CheckError::Misplaced {
                what: "a mass is a number only in a weight".into(),
                span: span.into(),
                label: "a mass in arithmetic".into(),
                help: "compare a mass with a ratio or another mass in a mass test: `mass(here, occupied) >= 30%`"
                    .into(),
            });
            return None;
        }
        let (at, of) = self.mass_ref(sc, r)?;
        if !matches!(at.split().0, Anchor::Here) {
            self.errors.push(CheckError::Misplaced {
                what: "a weight reads masses at `here` or a cell shifted from it".into(),
                span: r.at.span.into(),
                label: "varies within the instance".into(),
                help: "write `here` or `here + (dx, dy)`: a weight has one value per instance".into(),
            });
            return None;
        }
        Some((IntExpr::Mass { at, of }, Varies::PerInstance))
    }

    /// The cell and what is read there.
    fn mass_ref(&mut self, sc: &mut RuleScope, r: &MassRef) -> Option<(Pos, MassOf)> {
        let pos = self.position(sc, &r.at);
        let state = &r.state;
        let states = self.states(&crate::diag::Spanned::new(ast::StatesKind::Word(state.clone()), state.span));
        let single = states.and_then(|set| match State::ALL.into_iter().find(|s| StateSet::single(*s) == set) {
            Some(s) => Some(s),
            None => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Type::State.into(),
                    found: Type::States.into(),
                    span: state.span.into(),
                    help: Some("a single state: `empty`, `occupied`, `unknown` or `conflict`".into()),
                });
                None
            }
        });
        let of = match (r.kind.node, single?) {
            (MassKind::Mass, s) => MassOf::Mass(s),
            (MassKind::Belief, s @ (State::Empty | State::Occupied)) => MassOf::Belief(s),
            (MassKind::Plausibility, s @ (State::Empty | State::Occupied)) => MassOf::Plausibility(s),
            (_, _) => {
                self.errors.push(CheckError::Misplaced {
                    what: format!("`{}` is of `empty` or `occupied`", r.kind.node.name()),
                    span: state.span.into(),
                    label: "neither empty nor occupied".into(),
                    help: "`mass(P, unknown)` and `mass(P, conflict)` read m(Θ) and m(∅)".into(),
                });
                return None;
            }
        };
        Some((pos?, of))
    }
}

fn bound_span(bound: &Operand) -> Span {
    match bound {
        Operand::Literal(l) => l.span,
        Operand::Name(n) => n.span,
        Operand::Expr(e) => e.span,
    }
}
