//! Rules: weight, scope, binder, guard and body.

use super::error::{CheckError, Kind};
use super::params::{value_error, value_type};
use super::scope::RuleScope;
use super::types::Type;
use super::{Checker, Global};
use crate::ast::{self, LiteralKind, Operand};
use crate::diag::suggest;
use crate::ir::{self, Binder, Expr, RuleWeight, Value, VarKind};
use crate::map::StateSet;

/// The words that name state sets, in the order suggestions are tried.
pub(crate) const STATE_WORDS: [(&str, StateSet); 7] = [
    ("empty", StateSet::single(crate::map::State::Empty)),
    ("occupied", StateSet::single(crate::map::State::Occupied)),
    ("unknown", StateSet::single(crate::map::State::Unknown)),
    ("conflict", StateSet::single(crate::map::State::Conflict)),
    ("uncertain", StateSet::UNCERTAIN),
    ("fixed", StateSet::FIXED),
    ("any", StateSet::ALL),
];

impl Checker {
    pub(super) fn check_rule(&mut self, r: &ast::Rule) {
        if let Some(first) = self.rule_names.get(&r.name.node) {
            self.errors.push(CheckError::DuplicateName {
                kind: "rule",
                name: r.name.node.clone(),
                span: r.name.span.into(),
                first: (*first).into(),
                help: "rename one of the rules; rule names identify rules in `show` and `explain`",
            });
        } else {
            self.rule_names.insert(r.name.node.clone(), r.name.span);
        }
        let errors_before = self.errors.len();
        let mut scope = match &r.at {
            Some(states) => self.states(states),
            None => Some(StateSet::UNCERTAIN),
        };
        let mut sc = RuleScope::new(r);
        let (mut binder, mut each) = (None, None);
        match &r.binder {
            Some(b) if b.each => {
                let regions = self.regions_domain(&mut sc, &b.domain);
                let var = self.bind(&mut sc, &b.var, VarKind::Region, None);
                if let Some(at) = &r.at {
                    self.errors.push(CheckError::Misplaced {
                        what: "`at` does not apply to a rule `for each` region".into(),
                        span: at.span.into(),
                        label: "remove this".into(),
                        help: "a region rule has one instance per region; `regions(STATES, ...)` says which cells \
                               make up a region"
                            .into(),
                    });
                }
                scope = regions.map(|r| r.states);
                each = regions.map(|regions| ir::Each { var, regions, span: b.span });
            }
            Some(b) => {
                let family = self.family(&mut sc, &b.domain);
                let var = self.bind(&mut sc, &b.var, VarKind::Window, family.clone());
                binder = family.map(|family| Binder { var, family, span: b.span });
            }
            None => {}
        }
        let weight = self.rule_weight(&mut sc, &r.weight);
        let priority = match &r.weight.node {
            ast::Weight::Soft(_, Some(level)) => self.int_expr(level),
            _ => Some(0),
        };
        sc.in_guard = true;
        let guard = match &r.guard {
            Some(g) => self.expr(&mut sc, g),
            None => Expr::Bool(true),
        };
        sc.in_guard = false;
        let body = self.expr(&mut sc, &r.body);
        if self.errors.len() != errors_before {
            return;
        }
        let (Some(weight), Some(scope), Some(priority)) = (weight, scope, priority) else {
            return;
        };
        let rule = ir::Rule {
            name: r.name.node.clone(),
            span: r.span,
            weight,
            priority,
            scope,
            binder,
            each,
            guard,
            body,
            vars: sc.vars,
        };
        self.lint_rule(&rule, &sc.families);
        self.rules.push(rule);
    }

    fn rule_weight(&mut self, sc: &mut RuleScope, w: &crate::diag::Spanned<ast::Weight>) -> Option<RuleWeight> {
        let operand = match &w.node {
            ast::Weight::Hard => return Some(RuleWeight::Hard),
            ast::Weight::Soft(operand, _) => operand,
        };
        let not_positive =
            |text: String, help: String| CheckError::WeightNotPositive { text, span: operand.span().into(), help };
        match operand {
            Operand::Literal(lit) => match lit.node {
                LiteralKind::Int(0) => {
                    self.errors.push(not_positive(
                        "0".into(),
                        "weights are positive integers; to switch a rule off, remove it".into(),
                    ));
                    None
                }
                LiteralKind::Int(n) => Some(RuleWeight::Soft(n)),
                LiteralKind::Ratio { .. } => {
                    self.errors.push(CheckError::TypeMismatch {
                        expected: Type::Weight.into(),
                        found: Type::Ratio.into(),
                        span: lit.span.into(),
                        help: Some("weights are positive integers such as `10`".into()),
                    });
                    None
                }
            },
            Operand::Expr(e) => self.weight_expr(sc, e),
            Operand::Name(name) => match self.param_value(name)? {
                Value::Weight(n) => Some(RuleWeight::Soft(n)),
                Value::Int(n) if n > 0 => Some(RuleWeight::Soft(n.unsigned_abs())),
                Value::Int(_) => {
                    self.errors.push(not_positive(
                        name.node.clone(),
                        format!("parameter `{}` is 0; declare it as `weight` to keep it positive", name.node),
                    ));
                    None
                }
                found @ Value::Ratio(_) => {
                    self.errors.push(CheckError::TypeMismatch {
                        expected: Type::Weight.into(),
                        found: value_type(found).into(),
                        span: name.span.into(),
                        help: Some(format!("`{}` is a ratio parameter", name.node)),
                    });
                    None
                }
            },
        }
    }

    /// The value of the parameter `name`, which is marked used.
    pub(super) fn param_value(&mut self, name: &ast::Ident) -> Option<Value> {
        match self.globals.get(&name.node) {
            Some((Global::Param(i), _)) => {
                let i = *i;
                if let Some(used) = self.used_params.get_mut(i) {
                    *used = true;
                }
                self.params.get(i).map(|p| p.value)
            }
            Some((Global::Broken, _)) => None,
            Some((Global::Stencil(_), _)) => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Kind::Parameter,
                    found: Type::Stencil.into(),
                    span: name.span.into(),
                    help: Some(format!("use the stencil in `placements({})`", name.node)),
                });
                None
            }
            None => {
                let names: Vec<&str> = self.params.iter().map(|p| p.name.as_str()).collect();
                let help = suggest::closest(&name.node, names.iter().copied()).map(|s| format!("did you mean `{s}`?"));
                self.errors.push(CheckError::UnknownName {
                    kind: "parameter",
                    name: name.node.clone(),
                    span: name.span.into(),
                    help: help.or_else(|| Some(format!("declare it with `param {}: int = ...`", name.node))),
                });
                None
            }
        }
    }

    /// A state word or set.
    pub(super) fn states(&mut self, s: &ast::States) -> Option<StateSet> {
        let words: Vec<&ast::Ident> = match &s.node {
            ast::StatesKind::Word(w) => vec![w],
            ast::StatesKind::Set(ws) => ws.iter().collect(),
        };
        let mut set = StateSet::EMPTY;
        let mut ok = true;
        for w in words {
            match STATE_WORDS.iter().find(|(n, _)| *n == w.node) {
                Some((_, states)) => set = set.union(*states),
                None => {
                    ok = false;
                    let help = match suggest::closest(&w.node, STATE_WORDS.iter().map(|(n, _)| *n)) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None => "the states are `empty`, `occupied`, `unknown` and `conflict`; `uncertain`, `fixed` and `any` name sets of them".into(),
                    };
                    self.errors.push(CheckError::UnknownState { name: w.node.clone(), span: w.span.into(), help });
                }
            }
        }
        ok.then_some(set)
    }

    /// Binds a variable, reporting a clash with a visible variable or a global name.
    pub(super) fn bind(
        &mut self,
        sc: &mut RuleScope,
        name: &ast::Ident,
        kind: VarKind,
        family: Option<ir::Family>,
    ) -> ir::VarId {
        let clash = sc
            .lookup(&name.node)
            .and_then(|v| sc.info(v))
            .map(|info| ("variable", info.span))
            .or_else(|| self.globals.get(&name.node).map(|(_, span)| ("name", *span)));
        if let Some((kind, first)) = clash {
            self.errors.push(CheckError::DuplicateName {
                kind,
                name: name.node.clone(),
                span: name.span.into(),
                first: first.into(),
                help: if kind == "variable" {
                    "rename the inner variable; a variable may not hide another"
                } else {
                    "rename the variable; it may not hide a parameter or stencil"
                },
            });
        }
        sc.push(name, kind, family)
    }

    /// The error for a literal that is not a valid `ty`.
    pub(super) fn literal_error(&mut self, problem: super::error::ValueProblem, ty: Type, lit: &ast::Literal) {
        self.errors.push(value_error(problem, ty, &lit.node.to_string(), lit.span.into()));
    }
}
