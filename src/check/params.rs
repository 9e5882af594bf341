//! Parameter declarations, their values and `--set` overrides.

use super::error::{type_hint, CheckError, OverrideProblem, ValueProblem};
use super::types::Type;
use super::{Checker, Global};
use crate::ast::{self, LiteralKind};
use crate::diag::suggest;
use crate::ir::{Param, Ratio, Value};
use crate::parse::parse_literal;

/// The parameter types, in the order suggestions are tried.
const TYPES: [(&str, Type); 3] = [("int", Type::Int), ("ratio", Type::Ratio), ("weight", Type::Weight)];

pub(super) fn value_type(value: Value) -> Type {
    match value {
        Value::Int(_) => Type::Int,
        Value::Ratio(_) => Type::Ratio,
        Value::Weight(_) => Type::Weight,
    }
}

/// A literal's value as a ratio in [0, 1], or what is wrong with it.
pub(super) fn ratio_of(lit: LiteralKind) -> Result<Ratio, ValueProblem> {
    let (num, den) = match lit {
        LiteralKind::Int(n) => (n, 1),
        LiteralKind::Ratio { num, den, .. } => (num, den),
    };
    let ratio = Ratio::new(num, den).ok_or(ValueProblem::ZeroDenominator)?;
    if ratio.num > ratio.den {
        return Err(ValueProblem::AboveOne);
    }
    Ok(ratio)
}

/// A literal converted to a parameter type.
fn value_of(ty: Type, lit: LiteralKind) -> Result<Value, ValueProblem> {
    let found = match lit {
        LiteralKind::Int(_) => Type::Int,
        LiteralKind::Ratio { .. } => Type::Ratio,
    };
    match (ty, lit) {
        (Type::Int, LiteralKind::Int(n)) => i64::try_from(n).map(Value::Int).map_err(|_| ValueProblem::TooLarge),
        (Type::Weight, LiteralKind::Int(0)) => Err(ValueProblem::NotPositive),
        (Type::Weight, LiteralKind::Int(n)) => Ok(Value::Weight(n)),
        // `0` and `1` are ratios too; `70` is more likely a forgotten `%`.
        (Type::Ratio, LiteralKind::Int(n)) if n <= 1 => Ok(Value::Ratio(ratio_of(lit)?)),
        (Type::Ratio, LiteralKind::Ratio { .. }) => Ok(Value::Ratio(ratio_of(lit)?)),
        _ => Err(ValueProblem::WrongType { expected: ty, found }),
    }
}

impl Checker {
    /// Declares a parameter; a broken one is remembered so uses of it stay quiet.
    pub(super) fn declare_param(&mut self, p: &ast::Param) {
        if !self.claim_global(&p.name, "parameter") {
            return;
        }
        let ty = match TYPES.iter().find(|(n, _)| *n == p.ty.node) {
            Some((_, ty)) => *ty,
            None => {
                self.errors.push(CheckError::UnknownName {
                    kind: "type",
                    name: p.ty.node.clone(),
                    span: p.ty.span.into(),
                    help: Some(match suggest::closest(&p.ty.node, TYPES.iter().map(|(n, _)| *n)) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None => "the types are `int`, `ratio` and `weight`".into(),
                    }),
                });
                self.globals.insert(p.name.node.clone(), (Global::Broken, p.name.span));
                return;
            }
        };
        let range = match &p.range {
            Some(range) => match self.range(ty, range) {
                Some(r) => Some(r),
                None => {
                    self.globals.insert(p.name.node.clone(), (Global::Broken, p.name.span));
                    return;
                }
            },
            None => None,
        };
        let text = p.value.node.to_string();
        match value_within(ty, p.value.node, range) {
            Ok(value) => {
                let index = self.params.len();
                let name = p.name.node.clone();
                self.params.push(Param { name, value, span: p.span, overridden: false, range });
                self.globals.insert(p.name.node.clone(), (Global::Param(index), p.name.span));
            }
            Err(problem) => {
                self.errors.push(value_error(problem, ty, &text, p.value.span.into()));
                self.globals.insert(p.name.node.clone(), (Global::Broken, p.name.span));
            }
        }
    }

    /// `in LOW..HIGH` of a parameter of type `ty`: both ends of that type, LOW ≤ HIGH.
    fn range(
        &mut self,
        ty: Type,
        (low, high, span): &(ast::Literal, ast::Literal, crate::diag::Span),
    ) -> Option<(Value, Value)> {
        let mut end = |lit: &ast::Literal| match value_of(ty, lit.node) {
            Ok(v) => Some(v),
            Err(problem) => {
                self.errors.push(value_error(problem, ty, &lit.node.to_string(), lit.span.into()));
                None
            }
        };
        let (lo, hi) = (end(low), end(high));
        let (lo, hi) = (lo?, hi?);
        if lo.at_most(hi) != Some(true) {
            self.errors.push(CheckError::EmptyRange { range: format!("{lo}..{hi}"), span: (*span).into() });
            return None;
        }
        Some((lo, hi))
    }

    /// `override param NAME = VALUE [in LOW..HIGH]`: a new default (and range) for a
    /// declared parameter (a later `override` of the same name wins, and `--set` wins over both).
    pub(super) fn declare_override(&mut self, o: &ast::Override) {
        let index = match self.globals.get(&o.name.node) {
            Some((Global::Param(i), _)) => *i,
            Some((Global::Broken, _)) => return,
            found => {
                let names: Vec<&str> = self.params.iter().map(|p| p.name.as_str()).collect();
                let help = match (found, suggest::closest(&o.name.node, names.iter().copied())) {
                    (Some((Global::Stencil(_), _)), _) => format!("`{}` is a stencil, not a parameter", o.name.node),
                    (_, Some(s)) => format!("did you mean `{s}`?"),
                    _ => "`override param` changes the default of a parameter declared in this or an included file"
                        .into(),
                };
                self.errors.push(CheckError::UnknownName {
                    kind: "parameter",
                    name: o.name.node.clone(),
                    span: o.name.span.into(),
                    help: Some(help),
                });
                return;
            }
        };
        let Some(ty) = self.params.get(index).map(|p| value_type(p.value)) else { return };
        let range = match &o.range {
            Some(r) => match self.range(ty, r) {
                Some(r) => Some(r),
                None => return,
            },
            None => self.params[index].range,
        };
        let param = &mut self.params[index];
        param.range = range;
        match value_within(ty, o.value.node, range) {
            Ok(value) => param.value = value,
            Err(problem) => {
                let text = o.value.node.to_string();
                self.errors.push(value_error(problem, ty, &text, o.value.span.into()));
            }
        }
    }

    /// Applies `--set NAME=VALUE` overrides; a later one for the same name wins.
    pub(super) fn apply_overrides(&mut self, overrides: &[(String, String)]) {
        for (name, text) in overrides {
            let index = match self.globals.get(name) {
                Some((Global::Param(i), _)) => *i,
                Some((Global::Broken, _)) => continue,
                _ => {
                    let names: Vec<&str> = self.params.iter().map(|p| p.name.as_str()).collect();
                    let help = match suggest::closest(name, names.iter().copied()) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None if names.is_empty() => "this program has no parameters".into(),
                        None => format!("the parameters are {}", quoted_list(&names)),
                    };
                    self.errors.push(CheckError::UnknownOverride { name: name.clone(), span: None, help });
                    continue;
                }
            };
            let Some(param) = self.params.get_mut(index) else {
                continue;
            };
            let ty = value_type(param.value);
            let result = match parse_literal(text.trim()) {
                Ok(lit) => value_within(ty, lit.node, param.range).map_err(OverrideProblem::Value),
                Err(_) => Err(OverrideProblem::NotANumber(text.clone())),
            };
            match result {
                Ok(value) => {
                    param.value = value;
                    param.overridden = true;
                }
                Err(problem) => {
                    let help = match (&problem, param.range) {
                        (OverrideProblem::Value(ValueProblem::OutsideRange { .. }), Some((lo, hi))) => {
                            format!("`{name}` takes values from {lo} to {hi}; widen the range in its declaration to go beyond")
                        }
                        _ => format!("`{name}` is {ty}: write {}", type_hint(ty)),
                    };
                    self.errors.push(CheckError::OverrideValue {
                        name: name.clone(),
                        value: text.clone(),
                        problem,
                        span: param.span.into(),
                        help,
                    });
                }
            }
        }
    }
}

/// The error for a bad literal at `span` where a value of type `ty` was expected.
pub(super) fn value_error(problem: ValueProblem, ty: Type, text: &str, span: miette::SourceSpan) -> CheckError {
    let text = text.to_string();
    match problem {
        ValueProblem::WrongType { expected, found } => CheckError::TypeMismatch {
            expected: expected.into(),
            found: found.into(),
            span,
            help: Some(format!("write {}", type_hint(ty))),
        },
        ValueProblem::AboveOne => CheckError::RatioAboveOne { text, span },
        ValueProblem::ZeroDenominator => CheckError::ZeroDenominator { text, span },
        ValueProblem::NotPositive => CheckError::WeightNotPositive {
            text,
            span,
            help: "weights are positive integers; to switch a rule off, remove it".into(),
        },
        ValueProblem::OutsideRange { range } => CheckError::OutsideRange { text, range, span },
        ValueProblem::TooLarge => CheckError::SizeOutOfRange {
            what: "the number".into(),
            value: i128::from(i64::MAX) + 1,
            min: 0,
            max: i64::MAX,
            span,
            help: "use a smaller number".into(),
        },
    }
}

/// [`value_of`], and the value must lie in `range` (no range: every value does).
fn value_within(ty: Type, lit: LiteralKind, range: Option<(Value, Value)>) -> Result<Value, ValueProblem> {
    let v = value_of(ty, lit)?;
    match range {
        Some((lo, hi)) if lo.at_most(v) != Some(true) || v.at_most(hi) != Some(true) => {
            Err(ValueProblem::OutsideRange { range: format!("{lo}..{hi}") })
        }
        _ => Ok(v),
    }
}

/// `` `a`, `b` and `c` ``.
pub(super) fn quoted_list(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}
