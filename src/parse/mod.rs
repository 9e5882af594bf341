//! Parsing `.rules` text into the spanned [`crate::ast`].
//!
//! pest stays inside this module: one builder function per grammar rule,
//! children taken through a checked cursor (a tree the builder does not
//! expect is an internal error, never a panic). The one exception is
//! `concrete_tree`, pest's own tree, for the formatter (`crate::fmt`), which
//! needs every token as written, parentheses included, where the AST keeps meaning.

mod depth;
mod error;
mod syntax;

pub use error::ParseError;
pub(crate) use syntax::Rule;

use crate::ast::*;
use crate::diag::{Span, Spanned};
use pest::iterators::Pair;
use pest::Parser as _;
use syntax::Grammar;

/// Parses a whole program.
///
/// # Errors
/// [`ParseError::TooDeep`] for brackets, `not`s or `except`s nested past their limits; [`ParseError::Syntax`] at the
/// first text that breaks the grammar; [`ParseError::NumberTooLarge`] for a number beyond 64 bits;
/// [`ParseError::Internal`] (a bug).
pub fn parse(source: &str) -> Result<File, ParseError> {
    parse_at(source, 0)
}

thread_local! {
    /// Where the file being parsed starts in the text of its whole program
    /// (several files laid end to end, see `check::Sources`). A thread-local
    /// rather than a parameter of every builder: only [`span_of`] reads it.
    static BASE: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Every syntax error of a file that starts at byte `base` of its program's
/// text: after an error, parsing starts again at the next line that begins
/// a declaration (`param`, `stencil`, `rule`, `include`, `override`), so one
/// mistake does not hide the next. Empty when the file parses.
pub fn syntax_errors(source: &str, base: usize) -> Vec<ParseError> {
    let mut errors = Vec::new();
    let mut start = 0;
    while let Err(e) = parse_at(&source[start..], base + start) {
        let at = e.offset().saturating_sub(base);
        errors.push(e);
        // Too deep nesting and internal errors are not local: stop at the first.
        if errors.last().is_some_and(|e| matches!(e, ParseError::TooDeep { .. } | ParseError::Internal { .. })) {
            break;
        }
        match next_declaration(source, at.max(start) + 1) {
            Some(next) => start = next,
            None => break,
        }
    }
    errors
}

/// The offset of the first line at or after `from` that starts with a declaration keyword.
fn next_declaration(source: &str, from: usize) -> Option<usize> {
    const STARTS: [&str; 6] = ["param", "stencil", "rule", "include", "override", "revise"];
    let mut offset = 0;
    for line in source.split_inclusive('\n') {
        let line_start = offset;
        offset += line.len();
        if line_start < from {
            continue;
        }
        let word: String = line.chars().take_while(|c| c.is_ascii_alphabetic()).collect();
        if STARTS.contains(&word.as_str()) {
            return Some(line_start);
        }
    }
    None
}

/// [`parse`] for a file that starts at byte `base` of its program's text:
/// every span in the tree and in the error is shifted by `base`.
///
/// # Errors
/// Those of [`parse`].
pub fn parse_at(source: &str, base: usize) -> Result<File, ParseError> {
    let saved = BASE.with(|b| b.replace(base));
    // Errors made outside `span_of` (depth, pest's own) carry file offsets: shifted here.
    let result = (|| {
        depth::check(source).map_err(|e| e.shifted(base))?;
        let mut pairs =
            Grammar::parse(Rule::file, source).map_err(|e| syntax::syntax_error(&e, source).shifted(base))?;
        let file = pairs.next().ok_or(ParseError::Internal { rule: "file".into(), span: (base, 0).into() })?;
        build_file(file)
    })();
    BASE.with(|b| b.set(saved));
    result
}

/// pest's tree of a program that [`parse`] accepts: every token as written, with its span.
///
/// # Errors
/// Those of [`parse`].
pub(crate) fn concrete_tree(source: &str) -> Result<Pair<'_, Rule>, ParseError> {
    parse(source)?;
    let mut pairs = Grammar::parse(Rule::file, source).map_err(|e| syntax::syntax_error(&e, source))?;
    pairs.next().ok_or(ParseError::Internal { rule: "file".into(), span: (0, 0).into() })
}

/// Parses a parameter value as written after `=` or in `--set NAME=VALUE`.
///
/// # Errors
/// [`ParseError::Syntax`] unless `text` is one integer, decimal, percentage or fraction; [`ParseError::NumberTooLarge`]
/// for a number beyond 64 bits; [`ParseError::Internal`] (a bug).
pub fn parse_literal(text: &str) -> Result<Literal, ParseError> {
    let mut pairs = Grammar::parse(Rule::literal_only, text).map_err(|e| syntax::syntax_error(&e, text))?;
    let top = pairs.next().ok_or(ParseError::Internal { rule: "literal_only".into(), span: (0, 0).into() })?;
    let mut c = Children::of(top);
    build_literal(c.expect(Rule::literal)?)
}

/// The span of a pair without the blanks and comments pest lets trail after
/// a rule that ends in a repetition, so labels underline only the construct.
fn span_of(pair: &Pair<'_, Rule>) -> Span {
    let start = pair.as_span().start() + BASE.with(std::cell::Cell::get);
    let text = pair.as_str();
    if matches!(
        pair.as_rule(),
        Rule::row_text | Rule::stencil_row | Rule::stencil | Rule::file | Rule::include_path | Rule::path_text
    ) {
        return Span::new(start, start + text.len());
    }
    let mut kept = text.trim_end();
    // Outside stencil rows `#` only starts comments, which run to the end of the line.
    while let Some(hash) = kept.rfind('#').filter(|&h| !kept[h..].contains('\n')) {
        kept = kept[..hash].trim_end();
    }
    Span::new(start, start + kept.len())
}

fn internal(rule: Rule, span: Span) -> ParseError {
    ParseError::Internal { rule: format!("{rule:?}"), span: span.into() }
}

/// A checked cursor over the children of a pair that skips keywords and punctuation.
struct Children<'i> {
    pairs: std::iter::Peekable<pest::iterators::Pairs<'i, Rule>>,
    rule: Rule,
    span: Span,
}

impl<'i> Children<'i> {
    fn of(pair: Pair<'i, Rule>) -> Children<'i> {
        Children { rule: pair.as_rule(), span: span_of(&pair), pairs: pair.into_inner().peekable() }
    }

    fn skip_tokens(&mut self) {
        while self.pairs.peek().is_some_and(|p| syntax::is_token(p.as_rule())) {
            self.pairs.next();
        }
    }

    /// The next child, whatever its rule.
    fn next(&mut self) -> Result<Pair<'i, Rule>, ParseError> {
        self.skip_tokens();
        self.pairs.next().ok_or(internal(self.rule, self.span))
    }

    /// The next child, which must be `rule`.
    fn expect(&mut self, rule: Rule) -> Result<Pair<'i, Rule>, ParseError> {
        let pair = self.next()?;
        if pair.as_rule() == rule {
            Ok(pair)
        } else {
            Err(internal(pair.as_rule(), span_of(&pair)))
        }
    }

    /// The next child if it is `rule`.
    fn optional(&mut self, rule: Rule) -> Option<Pair<'i, Rule>> {
        self.skip_tokens();
        if self.pairs.peek().is_some_and(|p| p.as_rule() == rule) {
            self.pairs.next()
        } else {
            None
        }
    }

    /// Whether children other than tokens remain.
    fn has_more(&mut self) -> bool {
        self.skip_tokens();
        self.pairs.peek().is_some()
    }

    /// No child must remain.
    fn end(mut self) -> Result<(), ParseError> {
        self.skip_tokens();
        match self.pairs.next() {
            None => Ok(()),
            Some(p) => Err(internal(p.as_rule(), span_of(&p))),
        }
    }
}

/// The rule of the only token child of `pair` (a keyword), e.g. `kw_true` of `boolean`.
fn token_rule(pair: &Pair<'_, Rule>) -> Result<Rule, ParseError> {
    pair.clone().into_inner().next().map(|p| p.as_rule()).ok_or(internal(pair.as_rule(), span_of(pair)))
}

fn build_file(pair: Pair<'_, Rule>) -> Result<File, ParseError> {
    let mut items = Vec::new();
    for child in pair.into_inner() {
        match child.as_rule() {
            Rule::param => items.push(Item::Param(build_param(child)?)),
            Rule::stencil => items.push(Item::Stencil(build_stencil(child)?)),
            Rule::rule_decl => items.push(Item::Rule(Box::new(build_rule(child)?))),
            Rule::revise_decl => items.push(Item::Revise(Box::new(build_revise(child)?))),
            Rule::include => items.push(Item::Include(build_include(child)?)),
            Rule::override_decl => items.push(Item::Override(build_override(child)?)),
            Rule::EOI => {}
            other => return Err(internal(other, span_of(&child))),
        }
    }
    Ok(File { items })
}

fn build_include(pair: Pair<'_, Rule>) -> Result<Include, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let inner = c.next()?;
    let target = match inner.as_rule() {
        Rule::name => IncludeTarget::Builtin(build_name(inner)),
        Rule::include_path => {
            let mut p = Children::of(inner);
            let text = p.expect(Rule::path_text)?;
            let path = Spanned::new(text.as_str().to_string(), span_of(&text));
            p.end()?;
            IncludeTarget::Path(path)
        }
        other => return Err(internal(other, span_of(&inner))),
    };
    c.end()?;
    Ok(Include { target, span })
}

fn build_override(pair: Pair<'_, Rule>) -> Result<Override, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let name = build_name(c.expect(Rule::name)?);
    let value = build_literal(c.expect(Rule::literal)?)?;
    let range = c.optional(Rule::param_range).map(build_range).transpose()?;
    c.end()?;
    Ok(Override { name, value, range, span })
}

fn build_name(pair: Pair<'_, Rule>) -> Ident {
    Spanned::new(pair.as_str().to_string(), span_of(&pair))
}

fn build_param(pair: Pair<'_, Rule>) -> Result<Param, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let name = build_name(c.expect(Rule::name)?);
    let ty = build_name(c.expect(Rule::type_name)?);
    let value = build_literal(c.expect(Rule::literal)?)?;
    let range = c.optional(Rule::param_range).map(build_range).transpose()?;
    c.end()?;
    Ok(Param { name, ty, value, range, span })
}

/// `in LOW..HIGH`: both ends and the span of the whole range.
fn build_range(pair: Pair<'_, Rule>) -> Result<(Literal, Literal, Span), ParseError> {
    let range_span = span_of(&pair);
    let mut r = Children::of(pair);
    let low = build_literal(r.expect(Rule::literal)?)?;
    r.expect(Rule::range_op)?;
    let high = build_literal(r.expect(Rule::literal)?)?;
    r.end()?;
    Ok((low, high, range_span))
}

fn build_stencil(pair: Pair<'_, Rule>) -> Result<Stencil, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let name = build_name(c.expect(Rule::name)?);
    let mut rows = Vec::new();
    while let Some(row) = c.optional(Rule::stencil_row) {
        rows.push(build_stencil_row(row)?);
    }
    c.end()?;
    Ok(Stencil { name, rows, span })
}

fn build_stencil_row(pair: Pair<'_, Rule>) -> Result<Spanned<String>, ParseError> {
    let mut c = Children::of(pair);
    let text = c.expect(Rule::row_text)?;
    c.end()?;
    Ok(Spanned::new(text.as_str().to_string(), span_of(&text)))
}

fn build_rule(pair: Pair<'_, Rule>) -> Result<Rule_, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let name = build_name(c.expect(Rule::name)?);
    let weight = build_weight(c.next()?)?;
    let at =
        c.optional(Rule::at_clause).map(|p| Children::of(p).expect(Rule::states).and_then(build_states)).transpose()?;
    let binder = c.optional(Rule::for_clause).map(build_binder).transpose()?;
    let guard =
        c.optional(Rule::when_clause).map(|p| Children::of(p).expect(Rule::expr).and_then(build_expr)).transpose()?;
    let body = build_expr(Children::of(c.expect(Rule::then_clause)?).expect(Rule::expr)?)?;
    c.end()?;
    Ok(Rule_ { name, weight, at, binder, guard, body, span })
}

/// `revise STATE weight W` as the rule it stands for: `rule revise_STATE
/// weight W { at STATE then cell(here) is STATE }`, every part spanning the
/// state word (the checker marks its cells revisable).
fn build_revise(pair: Pair<'_, Rule>) -> Result<Rule_, ParseError> {
    use crate::ast::{Expr as AstExpr, ExprKind, IsRhs, PositionKind, StatesKind, View, ViewKind};
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let state = build_name(c.expect(Rule::state_word)?);
    let weight = build_weight(c.next()?)?;
    c.end()?;
    let at = Spanned::new(StatesKind::Word(state.clone()), state.span);
    let view = View { kind: ViewKind::Cell, at: Spanned::new(PositionKind::Here, state.span), span: state.span };
    let body: AstExpr = Spanned::new(ExprKind::Is { view, negated: false, rhs: IsRhs::States(at.clone()) }, state.span);
    let name = Spanned::new(format!("revise_{}", state.node), state.span);
    Ok(Rule_ { name, weight, at: Some(at), binder: None, guard: None, body, span })
}

/// The AST's rule node (named apart from pest's `Rule` enum).
type Rule_ = crate::ast::Rule;

fn build_weight(pair: Pair<'_, Rule>) -> Result<Spanned<Weight>, ParseError> {
    let span = span_of(&pair);
    match pair.as_rule() {
        Rule::hard => Ok(Spanned::new(Weight::Hard, span)),
        Rule::weighted => {
            let mut c = Children::of(pair);
            let operand = operand_of(build_arith(c.expect(Rule::sum)?)?);
            let level = match c.optional(Rule::priority) {
                Some(p) => {
                    let mut p = Children::of(p);
                    let level = build_arith(p.expect(Rule::arith)?)?;
                    p.end()?;
                    Some(level)
                }
                None => None,
            };
            c.end()?;
            Ok(Spanned::new(Weight::Soft(operand, level), span))
        }
        other => Err(internal(other, span)),
    }
}

fn build_states(pair: Pair<'_, Rule>) -> Result<States, ParseError> {
    let mut c = Children::of(pair);
    let states = build_states_of(c.next()?)?;
    c.end()?;
    Ok(states)
}

/// A `state_word` or a `state_set`.
fn build_states_of(inner: Pair<'_, Rule>) -> Result<States, ParseError> {
    let span = span_of(&inner);
    let kind = match inner.as_rule() {
        Rule::state_word => StatesKind::Word(build_name(inner)),
        Rule::state_set => {
            let mut words = Vec::new();
            let mut s = Children::of(inner);
            while s.has_more() {
                words.push(build_name(s.expect(Rule::state_word)?));
            }
            StatesKind::Set(words)
        }
        other => return Err(internal(other, span_of(&inner))),
    };
    Ok(Spanned::new(kind, span))
}

fn build_binder(pair: Pair<'_, Rule>) -> Result<Binder, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let each = c.optional(Rule::each_kw).is_some();
    let var = build_name(c.expect(Rule::name)?);
    let domain = build_domain(c.expect(Rule::domain)?)?;
    c.end()?;
    Ok(Binder { each, var, domain, span })
}

/// A lone number or name stays a literal or a name; anything else is arithmetic.
fn operand_of(e: IntExpr) -> Operand {
    match e.node {
        IntExprKind::Int(n) => Operand::Literal(Spanned::new(LiteralKind::Int(n), e.span)),
        IntExprKind::Name(name) => Operand::Name(name),
        _ => Operand::Expr(e),
    }
}

fn build_expr(pair: Pair<'_, Rule>) -> Result<Expr, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let mut parts = vec![build_conj(c.expect(Rule::conj)?)?];
    while c.has_more() {
        parts.push(build_conj(c.expect(Rule::conj)?)?);
    }
    Ok(flatten(parts, span, ExprKind::Or))
}

fn build_conj(pair: Pair<'_, Rule>) -> Result<Expr, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let mut parts = vec![build_unary(c.next()?)?];
    while c.has_more() {
        parts.push(build_unary(c.next()?)?);
    }
    Ok(flatten(parts, span, ExprKind::And))
}

/// One operand stays itself; several become `make(parts)`.
fn flatten(mut parts: Vec<Expr>, span: Span, make: fn(Vec<Expr>) -> ExprKind) -> Expr {
    if parts.len() == 1 {
        if let Some(only) = parts.pop() {
            return only;
        }
    }
    Spanned::new(make(parts), span)
}

/// Any child of `conj`: a negation or a primary expression.
fn build_unary(pair: Pair<'_, Rule>) -> Result<Expr, ParseError> {
    let span = span_of(&pair);
    match pair.as_rule() {
        Rule::negation => {
            let mut c = Children::of(pair);
            let inner = build_unary(c.next()?)?;
            c.end()?;
            Ok(Spanned::new(ExprKind::Not(Box::new(inner)), span))
        }
        Rule::expr => build_expr(pair),
        Rule::boolean => build_boolean(pair),
        Rule::comparison => build_comparison(pair),
        Rule::quantified => build_quantified(pair),
        Rule::mass_test => build_mass_test(pair),
        Rule::test => build_test(pair),
        other => Err(internal(other, span)),
    }
}

fn build_boolean(pair: Pair<'_, Rule>) -> Result<Expr, ParseError> {
    let span = span_of(&pair);
    let value = match token_rule(&pair)? {
        Rule::kw_true => true,
        Rule::kw_false => false,
        other => return Err(internal(other, span)),
    };
    Ok(Spanned::new(ExprKind::Bool(value), span))
}

fn build_comparison(pair: Pair<'_, Rule>) -> Result<Expr, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let lhs = build_arith(c.expect(Rule::sum)?)?;
    let cmp = build_cmp(c.expect(Rule::cmp)?)?;
    let right = c.next()?;
    let rhs = match right.as_rule() {
        Rule::bound_ratio => CompareRhs::Ratio(build_literal(right)?),
        Rule::sum => CompareRhs::Sum(build_arith(right)?),
        other => return Err(internal(other, span_of(&right))),
    };
    c.end()?;
    Ok(Spanned::new(ExprKind::Compare { lhs: Box::new(lhs), cmp, rhs: Box::new(rhs) }, span))
}

fn build_mass_test(pair: Pair<'_, Rule>) -> Result<Expr, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let lhs = build_mass_ref(c.expect(Rule::mass_ref)?)?;
    let cmp = build_cmp(c.expect(Rule::cmp)?)?;
    let right = c.next()?;
    let rhs = match right.as_rule() {
        Rule::bound_ratio => MassRhs::Bound(Operand::Literal(build_literal(right)?)),
        Rule::name => MassRhs::Bound(Operand::Name(build_name(right))),
        Rule::mass_ref => MassRhs::Mass(build_mass_ref(right)?),
        other => return Err(internal(other, span_of(&right))),
    };
    c.end()?;
    Ok(Spanned::new(ExprKind::Mass { lhs, cmp, rhs }, span))
}

fn build_mass_ref(pair: Pair<'_, Rule>) -> Result<MassRef, ParseError> {
    let mut c = Children::of(pair);
    let k = c.expect(Rule::mass_kind)?;
    let kind = match k.as_str() {
        "mass" => MassKind::Mass,
        "belief" => MassKind::Belief,
        "plausibility" => MassKind::Plausibility,
        _ => return Err(internal(Rule::mass_kind, span_of(&k))),
    };
    let kind = Spanned::new(kind, span_of(&k));
    let at = build_position(c.expect(Rule::position)?)?;
    let state = build_name(c.expect(Rule::state_word)?);
    c.end()?;
    Ok(MassRef { kind, at, state })
}

fn build_count(pair: Pair<'_, Rule>) -> Result<IntExpr, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let var = build_name(c.expect(Rule::name)?);
    let domain = build_domain(c.expect(Rule::domain)?)?;
    let cond = build_expr(c.expect(Rule::expr)?)?;
    c.end()?;
    Ok(Spanned::new(IntExprKind::Count { var, domain: Box::new(domain), cond: Box::new(cond) }, span))
}

fn build_cmp(pair: Pair<'_, Rule>) -> Result<Spanned<CmpOp>, ParseError> {
    let span = span_of(&pair);
    let op = match pair.as_str() {
        ">=" => CmpOp::Ge,
        ">" => CmpOp::Gt,
        "<=" => CmpOp::Le,
        "<" => CmpOp::Lt,
        "==" => CmpOp::Eq,
        "!=" => CmpOp::Ne,
        _ => return Err(internal(Rule::cmp, span)),
    };
    Ok(Spanned::new(op, span))
}

fn build_quantified(pair: Pair<'_, Rule>) -> Result<Expr, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let q = c.expect(Rule::quantifier)?;
    let q_span = span_of(&q);
    let quantifier = match token_rule(&q)? {
        Rule::kw_all => Quantifier::All,
        Rule::kw_any => Quantifier::Any,
        Rule::kw_some => Quantifier::Some,
        other => return Err(internal(other, q_span)),
    };
    let var = build_name(c.expect(Rule::name)?);
    let domain = build_domain(c.expect(Rule::domain)?)?;
    let cond = build_expr(c.expect(Rule::expr)?)?;
    c.end()?;
    Ok(Spanned::new(
        ExprKind::Quantified { quantifier: Spanned::new(quantifier, q_span), var, domain, cond: Box::new(cond) },
        span,
    ))
}

fn build_test(pair: Pair<'_, Rule>) -> Result<Expr, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let view = build_view(c.expect(Rule::view)?)?;
    let negated = c.optional(Rule::negated).is_some();
    let rhs_pair = c.next()?;
    let rhs = match rhs_pair.as_rule() {
        Rule::view => IsRhs::View(build_view(rhs_pair)?),
        Rule::states => IsRhs::States(build_states(rhs_pair)?),
        other => return Err(internal(other, span_of(&rhs_pair))),
    };
    c.end()?;
    Ok(Spanned::new(ExprKind::Is { view, negated, rhs }, span))
}

fn build_view(pair: Pair<'_, Rule>) -> Result<View, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let kind_pair = c.expect(Rule::view_kind)?;
    let kind = match token_rule(&kind_pair)? {
        Rule::kw_fused => ViewKind::Fused,
        Rule::kw_cell => ViewKind::Cell,
        other => return Err(internal(other, span_of(&kind_pair))),
    };
    let at = build_position(c.expect(Rule::position)?)?;
    c.end()?;
    Ok(View { kind, at, span })
}

/// `P` or `P + (dx, dy) + ...`.
fn build_position(pair: Pair<'_, Rule>) -> Result<Position, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let base = build_base_position(c.next()?)?;
    let mut offsets = Vec::new();
    while c.optional(Rule::plus).is_some() {
        let dx = build_offset(c.expect(Rule::offset)?)?;
        let dy = build_offset(c.expect(Rule::offset)?)?;
        offsets.push((dx, dy));
    }
    c.end()?;
    if offsets.is_empty() {
        return Ok(base);
    }
    Ok(Spanned::new(PositionKind::Shifted { base: Box::new(base), offsets }, span))
}

fn build_base_position(pair: Pair<'_, Rule>) -> Result<Position, ParseError> {
    let span = span_of(&pair);
    match pair.as_rule() {
        Rule::here => Ok(Spanned::new(PositionKind::Here, span)),
        Rule::name => Ok(Spanned::new(PositionKind::Name(pair.as_str().to_string()), span)),
        Rule::window_end => {
            let mut c = Children::of(pair);
            let last = c.expect(Rule::window_end_kind)?.as_str() == "last";
            let window = c.expect(Rule::name)?.as_str().to_string();
            c.end()?;
            Ok(Spanned::new(PositionKind::End { last, window }, span))
        }
        other => Err(internal(other, span)),
    }
}

fn build_domain(pair: Pair<'_, Rule>) -> Result<Domain, ParseError> {
    let mut c = Children::of(pair);
    let mut left = build_domain_term(c.next()?)?;
    while c.has_more() {
        let right = build_domain_term(c.next()?)?;
        let span = left.span.to(right.span);
        left = Spanned::new(DomainKind::Except(Box::new(left), Box::new(right)), span);
    }
    Ok(left)
}

/// Any child of `domain`.
fn build_domain_term(pair: Pair<'_, Rule>) -> Result<Domain, ParseError> {
    let span = span_of(&pair);
    match pair.as_rule() {
        Rule::domain => build_domain(pair),
        Rule::shape => build_shape(pair),
        Rule::group => {
            let mut c = Children::of(pair);
            let var = build_name(c.expect(Rule::name)?);
            let group = build_name(c.expect(Rule::group_name)?);
            c.end()?;
            Ok(Spanned::new(DomainKind::Group { var, group }, span))
        }
        Rule::here => Ok(Spanned::new(DomainKind::Here, span)),
        Rule::name => Ok(Spanned::new(DomainKind::Name(build_name(pair)), span)),
        other => Err(internal(other, span)),
    }
}

fn build_shape(pair: Pair<'_, Rule>) -> Result<Domain, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let name = build_name(c.expect(Rule::name)?);
    let mut args = Vec::new();
    while let Some(arg) = c.optional(Rule::arg) {
        args.push(build_arg(arg)?);
    }
    let shift = c.optional(Rule::shift).map(build_shift).transpose()?;
    let around = match c.optional(Rule::around) {
        Some(p) => {
            let mut a = Children::of(p);
            let at = build_position(a.expect(Rule::position)?)?;
            a.end()?;
            Some(Box::new(at))
        }
        None => None,
    };
    c.end()?;
    Ok(Spanned::new(DomainKind::Shape { name, args, shift, around }, span))
}

fn build_arg(pair: Pair<'_, Rule>) -> Result<Arg, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let inner = c.next()?;
    let kind = match inner.as_rule() {
        Rule::placement_on => {
            let mut p = Children::of(inner);
            let stencil = build_name(p.expect(Rule::name)?);
            let group = build_name(p.expect(Rule::group_name)?);
            p.end()?;
            ArgKind::On { stencil, group }
        }
        Rule::arith => {
            let e = build_arith(inner)?;
            match e.node {
                IntExprKind::Int(n) => ArgKind::Int(n),
                IntExprKind::Name(name) => ArgKind::Name(name),
                _ => ArgKind::Expr(e),
            }
        }
        Rule::arg_max => {
            let mut m = Children::of(inner);
            let e = build_arith(m.expect(Rule::arith)?)?;
            m.end()?;
            ArgKind::Max(e)
        }
        Rule::state_set => {
            let states = build_states_of(inner)?;
            ArgKind::States(states)
        }
        Rule::arg_range => {
            let mut r = Children::of(inner);
            let from = build_arith(r.expect(Rule::arith)?)?;
            r.expect(Rule::range_op)?;
            let to = build_arith(r.expect(Rule::arith)?)?;
            r.end()?;
            ArgKind::Range(from, to)
        }
        other => return Err(internal(other, span_of(&inner))),
    };
    c.end()?;
    Ok(Spanned::new(kind, span))
}

/// Integer arithmetic, folded to the left within a precedence level.
fn build_arith(pair: Pair<'_, Rule>) -> Result<IntExpr, ParseError> {
    let rule = pair.as_rule();
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    match rule {
        Rule::arith | Rule::arith_term | Rule::sum | Rule::sum_term => {
            let mut acc = build_arith(c.next()?)?;
            let mut operands = 1;
            while c.has_more() {
                let op_pair = c.next()?;
                operands += 1;
                if operands > depth::MAX_OPERANDS {
                    // The tree folds to the left, and the checker and evaluators recurse down it.
                    return Err(ParseError::ChainTooLong {
                        limit: depth::MAX_OPERANDS,
                        span: span_of(&op_pair).into(),
                    });
                }
                let op = match op_pair.as_str() {
                    "+" => IntOp::Add,
                    "-" => IntOp::Sub,
                    "*" => IntOp::Mul,
                    "/" => IntOp::Div,
                    _ => return Err(internal(op_pair.as_rule(), span_of(&op_pair))),
                };
                let rhs = build_arith(c.next()?)?;
                let joined = acc.span.to(rhs.span);
                acc = Spanned::new(IntExprKind::Binary { op, lhs: Box::new(acc), rhs: Box::new(rhs) }, joined);
            }
            Ok(acc)
        }
        Rule::arith_factor | Rule::sum_factor => {
            let first = c.next()?;
            let e = match first.as_rule() {
                Rule::neg_op => Spanned::new(IntExprKind::Neg(Box::new(build_arith(c.next()?)?)), span),
                Rule::count => build_count(first)?,
                Rule::mass_ref => Spanned::new(IntExprKind::Mass(Box::new(build_mass_ref(first)?)), span),
                Rule::size => {
                    let mut s = Children::of(first);
                    let name = build_name(s.expect(Rule::name)?);
                    s.end()?;
                    Spanned::new(IntExprKind::Size(name), span)
                }
                // Parentheses are tokens: the child is the inner `arith`, the span the whole factor.
                Rule::arith | Rule::sum => {
                    let inner = build_arith(first)?;
                    Spanned::new(inner.node, span)
                }
                Rule::arith_int => {
                    Spanned::new(IntExprKind::Int(parse_u64(first.as_str(), span_of(&first))?), span_of(&first))
                }
                Rule::name => {
                    let name = build_name(first);
                    let at = name.span;
                    Spanned::new(IntExprKind::Name(name), at)
                }
                other => return Err(internal(other, span_of(&first))),
            };
            c.end()?;
            Ok(e)
        }
        other => Err(internal(other, span)),
    }
}

fn build_shift(pair: Pair<'_, Rule>) -> Result<Shift, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let dx = build_offset(c.expect(Rule::offset)?)?;
    let dy = build_offset(c.expect(Rule::offset)?)?;
    c.end()?;
    Ok(Shift { dx, dy, span })
}

fn build_offset(pair: Pair<'_, Rule>) -> Result<Offset, ParseError> {
    let span = span_of(&pair);
    let mut c = Children::of(pair);
    let inner = c.next()?;
    let kind = match inner.as_rule() {
        Rule::arith => {
            let text = inner.as_str().to_owned();
            let e = build_arith(inner)?;
            let literal = |n: u64| i64::try_from(n).map_err(|_| too_large(&text, span));
            match e.node {
                IntExprKind::Int(n) => OffsetKind::Int(literal(n)?),
                // `-2`: a signed literal, as before arithmetic.
                IntExprKind::Neg(ref negated) if matches!(negated.node, IntExprKind::Int(_)) => {
                    let IntExprKind::Int(n) = negated.node else { return Err(internal(Rule::arith, span)) };
                    OffsetKind::Int(-literal(n)?)
                }
                IntExprKind::Name(name) => OffsetKind::Name(name),
                _ => OffsetKind::Expr(e),
            }
        }
        other => return Err(internal(other, span_of(&inner))),
    };
    c.end()?;
    Ok(Spanned::new(kind, span))
}

fn build_literal(pair: Pair<'_, Rule>) -> Result<Literal, ParseError> {
    let mut c = Children::of(pair);
    let inner = c.next()?;
    let span = span_of(&inner);
    let text = inner.as_str();
    let kind = match inner.as_rule() {
        Rule::integer => LiteralKind::Int(parse_u64(text, span)?),
        Rule::percent => {
            let (num, den) = parse_decimal(text.trim_end_matches('%'), span)?;
            let den = den.checked_mul(100).ok_or_else(|| too_large(text, span))?;
            LiteralKind::Ratio { num, den, form: RatioForm::Percent }
        }
        Rule::decimal => {
            let (num, den) = parse_decimal(text, span)?;
            LiteralKind::Ratio { num, den, form: RatioForm::Decimal }
        }
        Rule::fraction => {
            let (n, d) = text.split_once('/').ok_or(internal(Rule::fraction, span))?;
            LiteralKind::Ratio { num: parse_u64(n, span)?, den: parse_u64(d, span)?, form: RatioForm::Fraction }
        }
        other => return Err(internal(other, span)),
    };
    c.end()?;
    Ok(Spanned::new(kind, span))
}

fn too_large(text: &str, span: Span) -> ParseError {
    ParseError::NumberTooLarge { text: text.to_string(), span: span.into() }
}

fn parse_u64(text: &str, span: Span) -> Result<u64, ParseError> {
    text.parse::<u64>().map_err(|_| too_large(text, span))
}

/// `37.5` as 375/10: the digits without the point over a power of ten.
fn parse_decimal(text: &str, span: Span) -> Result<(u64, u64), ParseError> {
    let (whole, frac) = text.split_once('.').unwrap_or((text, ""));
    let digits = format!("{whole}{frac}");
    let num = parse_u64(&digits, span)?;
    let exp = u32::try_from(frac.len()).map_err(|_| too_large(text, span))?;
    let den = 10u64.checked_pow(exp).ok_or_else(|| too_large(text, span))?;
    Ok((num, den))
}
