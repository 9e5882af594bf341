//! Expressions: every node gets a type, every name a meaning.

use super::error::{CheckError, Kind};
use super::params::{ratio_of, value_type};
use super::scope::RuleScope;
use super::types::Type;
use super::{Checker, Global};
use crate::ast::{self, CmpOp, ExprKind, IsRhs, LiteralKind, Operand, Quantifier, ViewKind};
use crate::diag::suggest;
use crate::ir::{Bound, Cmp, Expr, Pos, Value, VarKind, View};

/// Stands in for an expression with errors, so checking can go on.
const PLACEHOLDER: Expr = Expr::Bool(true);

impl Checker {
    pub(super) fn expr(&mut self, sc: &mut RuleScope, e: &ast::Expr) -> Expr {
        match &e.node {
            ExprKind::Bool(b) => Expr::Bool(*b),
            ExprKind::Not(inner) => Expr::Not(Box::new(self.expr(sc, inner))),
            ExprKind::And(parts) => Expr::And(parts.iter().map(|p| self.expr(sc, p)).collect()),
            ExprKind::Or(parts) => Expr::Or(parts.iter().map(|p| self.expr(sc, p)).collect()),
            ExprKind::Is { view, negated, rhs } => {
                let test = self.is_test(sc, e, view, rhs).unwrap_or(PLACEHOLDER);
                if *negated {
                    Expr::Not(Box::new(test))
                } else {
                    test
                }
            }
            ExprKind::Compare { lhs, cmp, rhs } => {
                self.compare(sc, e.span, lhs, cmp_of(cmp.node), rhs).unwrap_or(PLACEHOLDER)
            }
            ExprKind::Mass { lhs, cmp, rhs } => {
                self.mass_test(sc, e.span, lhs, cmp_of(cmp.node), rhs).unwrap_or(PLACEHOLDER)
            }
            ExprKind::Quantified { quantifier, var, domain, cond } => match quantifier.node {
                Quantifier::Some => {
                    let over = self.family(sc, domain);
                    let var = self.bind(sc, var, VarKind::Window, over.clone());
                    let cond = Box::new(self.expr(sc, cond));
                    sc.pop();
                    match over {
                        Some(over) => Expr::Some { var, over, cond, span: e.span },
                        None => PLACEHOLDER,
                    }
                }
                Quantifier::All | Quantifier::Any => {
                    let over = self.pattern(sc, domain);
                    let var = self.bind(sc, var, VarKind::Cell, None);
                    let cond = Box::new(self.expr(sc, cond));
                    sc.pop();
                    let Some(over) = over else {
                        return PLACEHOLDER;
                    };
                    if quantifier.node == Quantifier::All {
                        Expr::All { var, over, cond, span: e.span }
                    } else {
                        Expr::Any { var, over, cond, span: e.span }
                    }
                }
            },
        }
    }

    fn is_test(&mut self, sc: &mut RuleScope, e: &ast::Expr, view: &ast::View, rhs: &IsRhs) -> Option<Expr> {
        let at = self.view(sc, view);
        match rhs {
            IsRhs::States(states) => {
                let states = self.states(states);
                Some(Expr::Is { view: view_of(view.kind), at: at?, states: states?, span: e.span })
            }
            IsRhs::View(other) => {
                let of = self.view(sc, other);
                if view.kind == ViewKind::Cell && other.kind == ViewKind::Fused {
                    return Some(Expr::IsFused { at: at?, of: of?, span: e.span });
                }
                let found = match other.kind {
                    ViewKind::Cell => Kind::AssumedState,
                    ViewKind::Fused => Kind::FusedState,
                };
                self.errors.push(CheckError::TypeMismatch {
                    expected: Type::States.into(),
                    found,
                    span: other.span.into(),
                    help: Some(
                        "only `cell(P) is fused(Q)` compares two cells: the assumed state of P with the fused state of Q".into(),
                    ),
                });
                None
            }
        }
    }

    /// The position a view reads; reports `cell(...)` inside a guard.
    fn view(&mut self, sc: &mut RuleScope, view: &ast::View) -> Option<Pos> {
        if view.kind == ViewKind::Cell && sc.in_guard {
            self.errors.push(CheckError::AssumedInGuard {
                text: format!("cell({})", position_text(&view.at)),
                span: view.span.into(),
            });
        }
        self.position(sc, &view.at)
    }

    /// A cell: `here`, a cell variable, a window end, or one of them moved by offsets.
    pub(super) fn position(&mut self, sc: &mut RuleScope, at: &ast::Position) -> Option<Pos> {
        match &at.node {
            ast::PositionKind::Here => Some(Pos::Here),
            ast::PositionKind::Shifted { base, offsets } => {
                let base = self.position(sc, base);
                let (mut dx, mut dy, mut ok) = (0i64, 0i64, true);
                for (x, y) in offsets {
                    match (self.offset(x), self.offset(y)) {
                        (Some(x), Some(y)) => {
                            dx += i64::from(x);
                            dy += i64::from(y);
                        }
                        _ => ok = false,
                    }
                }
                let (anchor, bx, by) = base?.split();
                let (dx, dy) = (dx + i64::from(bx), dy + i64::from(by));
                if !ok {
                    return None;
                }
                let limit = super::limits::MAX_OFFSET;
                if dx.abs() > limit || dy.abs() > limit {
                    self.errors.push(CheckError::SizeOutOfRange {
                        what: "the offset".into(),
                        value: i128::from(dx.abs().max(dy.abs())),
                        min: -limit,
                        max: limit,
                        span: at.span.into(),
                        help: format!("offsets are at most {limit} cells"),
                    });
                    return None;
                }
                Some(Pos::shifted(anchor, dx as i32, dy as i32))
            }
            ast::PositionKind::End { last, window } => {
                let ident = crate::diag::Spanned::new(window.clone(), at.span);
                let var = self.variable(sc, &ident, Type::Window)?;
                match (sc.info(var).map(|i| i.kind), sc.family(var)) {
                    (Some(VarKind::Window), Some(crate::ir::Family::Lines { .. })) => {
                        Some(if *last { Pos::Last(var) } else { Pos::First(var) })
                    }
                    (Some(VarKind::Window), None) => None,
                    (kind, _) => {
                        self.errors.push(CheckError::TypeMismatch {
                            expected: Kind::LinesWindow,
                            found: if kind == Some(VarKind::Cell) { Type::Cell.into() } else { Type::Window.into() },
                            span: at.span.into(),
                            help: Some("`first` and `last` are the end cells of a window of `lines(...)`".into()),
                        });
                        None
                    }
                }
            }
            ast::PositionKind::Name(name) => {
                let ident = crate::diag::Spanned::new(name.clone(), at.span);
                let var = self.variable(sc, &ident, Type::Cell)?;
                match sc.info(var).map(|i| i.kind) {
                    Some(VarKind::Cell) => Some(Pos::Var(var)),
                    kind => {
                        self.errors.push(CheckError::TypeMismatch {
                            expected: Type::Cell.into(),
                            found: if kind == Some(VarKind::Region) {
                                Type::Region.into()
                            } else {
                                Type::Window.into()
                            },
                            span: at.span.into(),
                            help: Some(format!(
                                "read the cells of the window with `all(n in {name}: ...)` or `count(n in {name}: ...)`"
                            )),
                        });
                        None
                    }
                }
            }
        }
    }

    /// The visible variable `name`, or an error explaining why it is not one.
    pub(super) fn variable(&mut self, sc: &RuleScope, name: &ast::Ident, expected: Type) -> Option<crate::ir::VarId> {
        if let Some(var) = sc.lookup(&name.node) {
            return Some(var);
        }
        let error = match self.globals.get(&name.node) {
            Some((Global::Broken, _)) => return None,
            Some((Global::Param(i), _)) => CheckError::TypeMismatch {
                expected: expected.into(),
                found: self.params.get(*i).map_or(Type::Int, |p| value_type(p.value)).into(),
                span: name.span.into(),
                help: Some(format!("`{}` is a parameter", name.node)),
            },
            Some((Global::Stencil(_), _)) => CheckError::TypeMismatch {
                expected: expected.into(),
                found: Type::Stencil.into(),
                span: name.span.into(),
                help: Some(format!("range over its placements with `some(p in placements({}): ...)`", name.node)),
            },
            None => {
                if let Some(bound) = sc.bound_elsewhere(&name.node) {
                    CheckError::OutOfScope { name: name.node.clone(), span: name.span.into(), bound: bound.into() }
                } else if let Some((_, rule)) =
                    self.bound_anywhere.iter().find(|(n, r)| *n == name.node && *r != sc.rule)
                {
                    CheckError::BinderOutsideRule {
                        name: name.node.clone(),
                        rule: rule.clone(),
                        span: name.span.into(),
                    }
                } else {
                    let visible: Vec<&str> =
                        sc.visible.iter().filter_map(|v| sc.info(*v)).map(|i| i.name.as_str()).collect();
                    let help = match suggest::closest(&name.node, visible.iter().copied()) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None if expected == Type::Cell => {
                            "a cell is `here` or a variable bound by `count`, `all` or `any`".into()
                        }
                        None => "bind a window with `for some w in FAMILY` or `some(w in FAMILY: ...)`".into(),
                    };
                    CheckError::UnknownName {
                        kind: "variable",
                        name: name.node.clone(),
                        span: name.span.into(),
                        help: Some(help),
                    }
                }
            }
        };
        self.errors.push(error);
        None
    }

    /// The right-hand side of a count comparison.
    pub(super) fn bound(&mut self, bound: &Operand) -> Option<Bound> {
        match bound {
            Operand::Literal(lit) => match lit.node {
                LiteralKind::Int(n) => Some(Bound::Count(n)),
                LiteralKind::Ratio { .. } => match ratio_of(lit.node) {
                    Ok(r) => Some(Bound::Fraction(r)),
                    Err(problem) => {
                        self.literal_error(problem, Type::Ratio, lit);
                        None
                    }
                },
            },
            Operand::Expr(e) => {
                let v = self.int_expr(e)?;
                if v < 0 {
                    self.errors.push(CheckError::SizeOutOfRange {
                        what: "the count bound".into(),
                        value: i128::from(v),
                        min: 0,
                        max: i64::MAX,
                        span: e.span.into(),
                        help: "a count is at least 0: compare with 0 or write the test the other way round".into(),
                    });
                    return None;
                }
                Some(Bound::Count(v.unsigned_abs()))
            }
            Operand::Name(name) => match self.param_value(name)? {
                Value::Int(n) => Some(Bound::Count(n.unsigned_abs())),
                Value::Ratio(r) => Some(Bound::Fraction(r)),
                found @ Value::Weight(_) => {
                    self.errors.push(CheckError::TypeMismatch {
                        expected: Kind::IntOrRatio,
                        found: value_type(found).into(),
                        span: name.span.into(),
                        help: Some(format!("`{}` is a weight; declare the threshold as `int` or `ratio`", name.node)),
                    });
                    None
                }
            },
        }
    }

    /// An integer argument: a literal, an `int` parameter or arithmetic on
    /// them, which must not be negative here (a size, radius or count).
    pub(super) fn int_operand(&mut self, value: &ast::Arg) -> Option<u64> {
        match &value.node {
            ast::ArgKind::Int(n) => Some(*n),
            ast::ArgKind::Name(name) => self.int_param(name).map(i64::unsigned_abs),
            ast::ArgKind::Expr(e) => {
                let v = self.int_expr(e)?;
                if v < 0 {
                    self.errors.push(CheckError::SizeOutOfRange {
                        what: "the value".into(),
                        value: i128::from(v),
                        min: 0,
                        max: i64::MAX,
                        span: e.span.into(),
                        help: "sizes, radii, lengths and counts are at least 0".into(),
                    });
                    return None;
                }
                Some(v.unsigned_abs())
            }
            ast::ArgKind::On { .. } | ast::ArgKind::Max(_) | ast::ArgKind::States(_) | ast::ArgKind::Range(..) => {
                let (found, help) = match &value.node {
                    ast::ArgKind::On { .. } => (Kind::StencilGroup, "`S on L` is an argument of `placements` only"),
                    ast::ArgKind::Max(_) => (Kind::Regions, "`max N` is an argument of `regions` only"),
                    ast::ArgKind::Range(..) => {
                        (Kind::Range, "a range of lengths is the first argument of `lines` only")
                    }
                    _ => (Type::States.into(), "a state set is an argument of `regions` only"),
                };
                self.errors.push(CheckError::TypeMismatch {
                    expected: Type::Int.into(),
                    found,
                    span: value.span.into(),
                    help: Some(help.into()),
                });
                None
            }
        }
    }

    /// The value of an `int` parameter (a type error for any other).
    fn int_param(&mut self, name: &ast::Ident) -> Option<i64> {
        match self.param_value(name)? {
            Value::Int(n) => Some(n),
            found => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Type::Int.into(),
                    found: value_type(found).into(),
                    span: name.span.into(),
                    help: Some(format!("`{}` must be declared as `int`", name.node)),
                });
                None
            }
        }
    }

    /// The value of integer arithmetic, computed exactly in 64 bits: an
    /// overflow or a division by zero is an error at the operation.
    pub(super) fn int_expr(&mut self, e: &ast::IntExpr) -> Option<i64> {
        use ast::{IntExprKind, IntOp};
        match &e.node {
            IntExprKind::Int(n) => match i64::try_from(*n) {
                Ok(v) => Some(v),
                Err(_) => {
                    self.errors.push(CheckError::ArithmeticOverflow { span: e.span.into() });
                    None
                }
            },
            IntExprKind::Name(name) => self.int_param(name),
            IntExprKind::Count { .. } | IntExprKind::Size(_) | IntExprKind::Mass(_) => {
                self.errors.push(CheckError::Misplaced {
                    what: "a count, size or mass is not known before grounding".into(),
                    span: e.span.into(),
                    label: "varies from cell to cell".into(),
                    help: "sizes, radii, offsets and count bounds are numbers and parameters; compare counts in \
                           `when` or `then`"
                        .into(),
                });
                None
            }
            IntExprKind::Neg(inner) => {
                let v = self.int_expr(inner)?;
                self.checked(v.checked_neg(), e)
            }
            IntExprKind::Binary { op, lhs, rhs } => {
                // Both sides, so that every error in them is reported.
                let (a, b) = (self.int_expr(lhs), self.int_expr(rhs));
                let (a, b) = (a?, b?);
                let value = match op {
                    IntOp::Add => a.checked_add(b),
                    IntOp::Sub => a.checked_sub(b),
                    IntOp::Mul => a.checked_mul(b),
                    IntOp::Div if b == 0 => {
                        self.errors.push(CheckError::DivisionByZero { span: rhs.span.into() });
                        return None;
                    }
                    IntOp::Div => a.checked_div(b),
                };
                self.checked(value, e)
            }
        }
    }

    fn checked(&mut self, value: Option<i64>, e: &ast::IntExpr) -> Option<i64> {
        if value.is_none() {
            self.errors.push(CheckError::ArithmeticOverflow { span: e.span.into() });
        }
        value
    }
}

/// A position as written, for messages.
fn position_text(at: &ast::Position) -> String {
    match &at.node {
        ast::PositionKind::Here => "here".into(),
        ast::PositionKind::Name(n) => n.clone(),
        ast::PositionKind::End { last, window } => format!("{}({window})", if *last { "last" } else { "first" }),
        ast::PositionKind::Shifted { base, offsets } => {
            format!("{}{}", position_text(base), " + (...)".repeat(offsets.len()))
        }
    }
}

fn view_of(kind: ViewKind) -> View {
    match kind {
        ViewKind::Fused => View::Fused,
        ViewKind::Cell => View::Assumed,
    }
}

fn cmp_of(op: CmpOp) -> Cmp {
    match op {
        CmpOp::Ge => Cmp::Ge,
        CmpOp::Gt => Cmp::Gt,
        CmpOp::Le => Cmp::Le,
        CmpOp::Lt => Cmp::Lt,
        CmpOp::Eq => Cmp::Eq,
        CmpOp::Ne => Cmp::Ne,
    }
}
