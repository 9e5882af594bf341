//! The variables of one rule: which are bound, which are in scope.

use crate::ast::{self, ExprKind};
use crate::diag::Span;
use crate::ir::{Family, VarId, VarInfo, VarKind};

/// The variables of the rule being checked.
pub(super) struct RuleScope {
    pub rule: String,
    pub vars: Vec<VarInfo>,
    /// The family a window variable ranges over (`None` for cell variables).
    pub families: Vec<Option<Family>>,
    /// Variables visible at the current point, innermost last.
    pub visible: Vec<VarId>,
    /// Every binding in this rule's text, to explain out-of-scope uses.
    pub bindings: Vec<(String, Span)>,
    /// True while checking the guard.
    pub in_guard: bool,
}

impl RuleScope {
    pub fn new(rule: &ast::Rule) -> RuleScope {
        RuleScope {
            rule: rule.name.node.clone(),
            vars: Vec::new(),
            families: Vec::new(),
            visible: Vec::new(),
            bindings: bound_scopes(rule),
            in_guard: false,
        }
    }

    /// The visible variable called `name`.
    pub fn lookup(&self, name: &str) -> Option<VarId> {
        self.visible.iter().rev().copied().find(|v| self.info(*v).is_some_and(|i| i.name == name))
    }

    pub fn info(&self, var: VarId) -> Option<&VarInfo> {
        self.vars.get(var.0 as usize)
    }

    pub fn family(&self, var: VarId) -> Option<&Family> {
        self.families.get(var.0 as usize).and_then(Option::as_ref)
    }

    /// Adds a variable and makes it visible; `pop` hides it again.
    pub fn push(&mut self, name: &ast::Ident, kind: VarKind, family: Option<Family>) -> VarId {
        let id = VarId(self.vars.len() as u32);
        self.vars.push(VarInfo { name: name.node.clone(), kind, span: name.span });
        self.families.push(family);
        self.visible.push(id);
        id
    }

    pub fn pop(&mut self) {
        self.visible.pop();
    }

    /// The span of the construct that binds `name` somewhere in this rule.
    pub fn bound_elsewhere(&self, name: &str) -> Option<Span> {
        self.bindings.iter().find(|(n, _)| n == name).map(|(_, span)| *span)
    }
}

/// Every variable name bound in a rule, with the span of its binding's name.
pub(super) fn bound_names(rule: &ast::Rule) -> Vec<(String, Span)> {
    let mut out = Vec::new();
    if let Some(b) = &rule.binder {
        out.push((b.var.node.clone(), b.var.span));
    }
    let mut visit = |e: &ast::Expr| collect(e, &mut out, false);
    if let Some(g) = &rule.guard {
        visit(g);
    }
    visit(&rule.body);
    out
}

/// Every variable name bound in a rule, with the span where it is visible.
fn bound_scopes(rule: &ast::Rule) -> Vec<(String, Span)> {
    let mut out = Vec::new();
    if let Some(b) = &rule.binder {
        out.push((b.var.node.clone(), rule.span));
    }
    if let Some(g) = &rule.guard {
        collect(g, &mut out, true);
    }
    collect(&rule.body, &mut out, true);
    out
}

/// Pushes the variables bound in `e`; with `whole`, the span of the binding
/// expression instead of the variable's name.
fn collect(e: &ast::Expr, out: &mut Vec<(String, Span)>, whole: bool) {
    match &e.node {
        ExprKind::Bool(_) | ExprKind::Is { .. } | ExprKind::Mass { .. } => {}
        ExprKind::Not(inner) => collect(inner, out, whole),
        ExprKind::And(parts) | ExprKind::Or(parts) => {
            for p in parts {
                collect(p, out, whole);
            }
        }
        ExprKind::Compare { lhs, rhs, .. } => {
            collect_int(lhs, out, whole);
            if let ast::CompareRhs::Sum(rhs) = &**rhs {
                collect_int(rhs, out, whole);
            }
        }
        ExprKind::Quantified { var, cond, .. } => {
            out.push((var.node.clone(), if whole { e.span } else { var.span }));
            collect(cond, out, whole);
        }
    }
}

/// [`collect`] for the counts in integer arithmetic.
fn collect_int(e: &ast::IntExpr, out: &mut Vec<(String, Span)>, whole: bool) {
    match &e.node {
        ast::IntExprKind::Int(_)
        | ast::IntExprKind::Name(_)
        | ast::IntExprKind::Size(_)
        | ast::IntExprKind::Mass(_) => {}
        ast::IntExprKind::Count { var, cond, .. } => {
            out.push((var.node.clone(), if whole { e.span } else { var.span }));
            collect(cond, out, whole);
        }
        ast::IntExprKind::Neg(inner) => collect_int(inner, out, whole),
        ast::IntExprKind::Binary { lhs, rhs, .. } => {
            collect_int(lhs, out, whole);
            collect_int(rhs, out, whole);
        }
    }
}
