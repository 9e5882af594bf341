//! Comparisons and scaled weights: integer arithmetic over counts and sizes,
//! kept linear so that grounding can lower it to one counter.

use super::error::CheckError;
use super::limits::MAX_COEFFICIENT;
use super::params::value_type;
use super::scope::RuleScope;
use super::types::Type;
use super::Checker;
use crate::ast::{self, CompareRhs, IntExprKind, LiteralKind, Operand};
use crate::diag::{Span, Spanned};
use crate::ir::{Cmp, Expr, IntExpr, IntOp, Value, VarKind};

/// What an integer expression varies with, from the checker's point of view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Varies {
    /// Known now: literals and parameters, folded to a constant.
    Never,
    /// Known per instance at grounding: `size(r)`.
    PerInstance,
    /// A count of cells.
    Count,
}

/// Where integer arithmetic with counts and sizes stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Place {
    /// A side of a comparison: counts and `int` parameters.
    Compare,
    /// A rule's weight: sizes, `int` and `weight` parameters, no counts.
    Weight,
}

impl Checker {
    /// `lhs cmp rhs`: the paper's `count(...) CMP bound` when one count faces a
    /// constant or a ratio, otherwise a linear [`Expr::Compare`].
    pub(super) fn compare(
        &mut self,
        sc: &mut RuleScope,
        span: Span,
        lhs: &ast::IntExpr,
        cmp: Cmp,
        rhs: &CompareRhs,
    ) -> Option<Expr> {
        if let IntExprKind::Count { var, domain, cond } = &lhs.node {
            let bound = match rhs {
                CompareRhs::Ratio(lit) => Some(Operand::Literal(lit.clone())),
                CompareRhs::Sum(e) if !mentions_instance(e) => Some(operand_of(e)),
                CompareRhs::Sum(_) => None,
            };
            if let Some(bound) = bound {
                return self.count_bound(sc, span, var, domain, cond, cmp, &bound);
            }
        }
        let CompareRhs::Sum(rhs) = rhs else {
            let CompareRhs::Ratio(lit) = rhs else { return None };
            self.linear(sc, lhs, Place::Compare);
            self.errors.push(CheckError::TypeMismatch {
                expected: Type::Int.into(),
                found: Type::Ratio.into(),
                span: lit.span.into(),
                help: Some(
                    "a ratio is a share of the cells of one count (`count(...) >= 75%`); with more terms, \
                     scale by hand: `4 * count(a) >= 3 * count(b)`"
                        .into(),
                ),
            });
            return None;
        };
        let left = self.linear(sc, lhs, Place::Compare);
        let right = self.linear(sc, rhs, Place::Compare);
        let ((lhs, _), (rhs, _)) = (left?, right?);
        let difference = IntExpr::Binary { op: IntOp::Sub, lhs: Box::new(lhs.clone()), rhs: Box::new(rhs.clone()) };
        let largest = largest_coefficient(&difference, 1);
        if largest > i128::from(MAX_COEFFICIENT) {
            self.errors.push(CheckError::SizeOutOfRange {
                what: "a count's multiple".into(),
                value: largest,
                min: 0,
                max: MAX_COEFFICIENT,
                span: span.into(),
                help: format!(
                    "a count taken c times is lowered as a counter over c times its cells; the limit is {MAX_COEFFICIENT}"
                ),
            });
            return None;
        }
        Some(Expr::Compare { lhs, cmp, rhs, span })
    }

    /// `count(var in domain: cond) cmp bound` with a constant or ratio bound.
    #[allow(clippy::too_many_arguments)]
    fn count_bound(
        &mut self,
        sc: &mut RuleScope,
        span: Span,
        var: &ast::Ident,
        domain: &ast::Domain,
        cond: &ast::Expr,
        cmp: Cmp,
        bound: &Operand,
    ) -> Option<Expr> {
        let over = self.pattern(sc, domain);
        let bound = self.bound(bound);
        let var = self.bind(sc, var, VarKind::Cell, None);
        let cond = self.expr(sc, cond);
        sc.pop();
        Some(Expr::Count { var, over: over?, cond: Box::new(cond), cmp, bound: bound?, span })
    }

    /// Checks integer arithmetic over counts (in comparisons) and sizes,
    /// folding what is known now into constants.
    pub(super) fn linear(&mut self, sc: &mut RuleScope, e: &ast::IntExpr, place: Place) -> Option<(IntExpr, Varies)> {
        match &e.node {
            IntExprKind::Int(n) => match i64::try_from(*n) {
                Ok(v) => Some((IntExpr::Const(v), Varies::Never)),
                Err(_) => {
                    self.errors.push(CheckError::ArithmeticOverflow { span: e.span.into() });
                    None
                }
            },
            IntExprKind::Name(name) => {
                let v = match (self.param_value(name)?, place) {
                    (Value::Int(n), _) => n,
                    (Value::Weight(w), Place::Weight) => i64::try_from(w).unwrap_or(i64::MAX),
                    (found, _) => {
                        let help = match found {
                            Value::Ratio(_) => "a ratio compares with a single count, as in `count(...) >= ratio`",
                            _ => "declare the parameter as `int` to use it in arithmetic",
                        };
                        self.errors.push(CheckError::TypeMismatch {
                            expected: Type::Int.into(),
                            found: value_type(found).into(),
                            span: name.span.into(),
                            help: Some(help.into()),
                        });
                        return None;
                    }
                };
                Some((IntExpr::Const(v), Varies::Never))
            }
            IntExprKind::Count { var, domain, cond } => {
                if place == Place::Weight {
                    self.errors.push(CheckError::Misplaced {
                        what: "a weight cannot count cells".into(),
                        span: e.span.into(),
                        label: "a count".into(),
                        help: "a weight may scale with `size(r)` of the region of `for each`; test counts in `when`"
                            .into(),
                    });
                    return None;
                }
                let over = self.pattern(sc, domain);
                let var = self.bind(sc, var, VarKind::Cell, None);
                let cond = self.expr(sc, cond);
                sc.pop();
                Some((IntExpr::Count { var, over: over?, cond: Box::new(cond) }, Varies::Count))
            }
            IntExprKind::Size(name) => {
                let var = self.variable(sc, name, Type::Region)?;
                match sc.info(var).map(|i| i.kind) {
                    Some(VarKind::Window) if place == Place::Weight => {
                        self.errors.push(CheckError::Misplaced {
                            what: "a weight cannot scale with a window".into(),
                            span: name.span.into(),
                            label: "a window".into(),
                            help: "an instance of `for some` stands for all its windows at once; a weight may \
                                   scale with the region of `for each`"
                                .into(),
                        });
                        None
                    }
                    Some(VarKind::Region | VarKind::Window) => Some((IntExpr::Size(var), Varies::PerInstance)),
                    _ => {
                        self.errors.push(CheckError::TypeMismatch {
                            expected: Type::Region.into(),
                            found: Type::Cell.into(),
                            span: name.span.into(),
                            help: Some("`size` counts the cells of a region (`for each`) or of a window".into()),
                        });
                        None
                    }
                }
            }
            IntExprKind::Mass(r) => self.weight_mass(sc, r, e.span, place),
            IntExprKind::Neg(inner) => {
                let (v, varies) = self.linear(sc, inner, place)?;
                match v {
                    IntExpr::Const(c) => self.folded(c.checked_neg(), e.span),
                    v => Some((IntExpr::Neg(Box::new(v)), varies)),
                }
            }
            IntExprKind::Binary { op, lhs, rhs } => {
                let (a, b) = (self.linear(sc, lhs, place), self.linear(sc, rhs, place));
                let ((a, va), (b, vb)) = (a?, b?);
                let op = int_op(*op);
                if let (IntExpr::Const(x), IntExpr::Const(y)) = (&a, &b) {
                    let value = match op {
                        IntOp::Add => x.checked_add(*y),
                        IntOp::Sub => x.checked_sub(*y),
                        IntOp::Mul => x.checked_mul(*y),
                        IntOp::Div if *y == 0 => {
                            self.errors.push(CheckError::DivisionByZero { span: rhs.span.into() });
                            return None;
                        }
                        IntOp::Div => x.checked_div(*y),
                    };
                    return self.folded(value, e.span);
                }
                match op {
                    IntOp::Mul if va != Varies::Never && vb != Varies::Never => {
                        self.errors.push(CheckError::NotLinear {
                            what: "two values that vary are multiplied".into(),
                            span: e.span.into(),
                            help: "multiply a count, a size or a mass by a number or an `int` parameter only".into(),
                        });
                        return None;
                    }
                    IntOp::Div if vb != Varies::Never => {
                        self.errors.push(CheckError::NotLinear {
                            what: "the divisor varies".into(),
                            span: rhs.span.into(),
                            help: "divide by a number or an `int` parameter only".into(),
                        });
                        return None;
                    }
                    IntOp::Div if va == Varies::Count => {
                        self.errors.push(CheckError::NotLinear {
                            what: "a count is divided".into(),
                            span: e.span.into(),
                            help: "multiply the other side instead: `count(...) / 2 >= k` is `count(...) >= 2 * k`"
                                .into(),
                        });
                        return None;
                    }
                    _ => {}
                }
                Some((IntExpr::Binary { op, lhs: Box::new(a), rhs: Box::new(b) }, va.max(vb)))
            }
        }
    }

    fn folded(&mut self, value: Option<i64>, span: Span) -> Option<(IntExpr, Varies)> {
        match value {
            Some(v) => Some((IntExpr::Const(v), Varies::Never)),
            None => {
                self.errors.push(CheckError::ArithmeticOverflow { span: span.into() });
                None
            }
        }
    }

    /// A weight written as arithmetic: a constant folded to `weight N`, or a
    /// per-instance weight over sizes.
    pub(super) fn weight_expr(&mut self, sc: &mut RuleScope, e: &ast::IntExpr) -> Option<crate::ir::RuleWeight> {
        let (w, _) = self.linear(sc, e, Place::Weight)?;
        match w {
            IntExpr::Const(n) if n >= 1 => Some(crate::ir::RuleWeight::Soft(n.unsigned_abs())),
            IntExpr::Const(n) => {
                self.errors.push(CheckError::WeightNotPositive {
                    text: n.to_string(),
                    span: e.span.into(),
                    help: "weights are positive integers; to switch a rule off, remove it".into(),
                });
                None
            }
            scaled => Some(crate::ir::RuleWeight::Scaled(scaled)),
        }
    }
}

/// Whether arithmetic mentions a count or a size.
pub(super) fn mentions_instance(e: &ast::IntExpr) -> bool {
    match &e.node {
        IntExprKind::Int(_) | IntExprKind::Name(_) => false,
        IntExprKind::Count { .. } | IntExprKind::Size(_) | IntExprKind::Mass(_) => true,
        IntExprKind::Neg(inner) => mentions_instance(inner),
        IntExprKind::Binary { lhs, rhs, .. } => mentions_instance(lhs) || mentions_instance(rhs),
    }
}

/// The largest multiple of any count in `e` times `scale`, in magnitude.
fn largest_coefficient(e: &IntExpr, scale: i128) -> i128 {
    match e {
        IntExpr::Const(_) | IntExpr::Size(_) | IntExpr::Mass { .. } => 0,
        IntExpr::Count { .. } => scale.abs(),
        IntExpr::Neg(inner) => largest_coefficient(inner, scale),
        IntExpr::Binary { op: IntOp::Add | IntOp::Sub, lhs, rhs } => {
            largest_coefficient(lhs, scale).max(largest_coefficient(rhs, scale))
        }
        IntExpr::Binary { op: IntOp::Mul, lhs, rhs } => match (&**lhs, &**rhs) {
            (IntExpr::Const(c), other) | (other, IntExpr::Const(c)) => {
                largest_coefficient(other, scale.saturating_mul(i128::from(*c)))
            }
            _ => 0,
        },
        IntExpr::Binary { op: IntOp::Div, .. } => 0,
    }
}

fn int_op(op: ast::IntOp) -> IntOp {
    match op {
        ast::IntOp::Add => IntOp::Add,
        ast::IntOp::Sub => IntOp::Sub,
        ast::IntOp::Mul => IntOp::Mul,
        ast::IntOp::Div => IntOp::Div,
    }
}

/// A lone number or name of arithmetic as the operand of a count bound.
pub(super) fn operand_of(e: &ast::IntExpr) -> Operand {
    match &e.node {
        IntExprKind::Int(n) => Operand::Literal(Spanned::new(LiteralKind::Int(*n), e.span)),
        IntExprKind::Name(name) => Operand::Name(name.clone()),
        _ => Operand::Expr(e.clone()),
    }
}
