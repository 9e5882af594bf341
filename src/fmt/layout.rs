//! The walk over pest's tree: where lines break and which tokens are spaced.
//! Declarations start at the left margin, a rule's clauses and a stencil's
//! rows are indented; everything else is one line, spaced by [`spaced`].

use super::lines::Lines;
use super::FmtError;
use crate::parse::Rule;
use pest::iterators::Pair;

/// The indentation of a rule's clauses and a stencil's rows.
const INDENT: usize = 2;
/// How much further a comment inside a construct moves the rest of it.
const CONTINUE: usize = 4;
/// `and` and `or` that start a line of a clause end where `when` and `then` end.
const AND_INDENT: usize = INDENT + "when".len() - "and".len();
const OR_INDENT: usize = INDENT + "when".len() - "or".len();

pub(super) fn layout(file: Pair<'_, Rule>, source: &str) -> Result<String, FmtError> {
    let mut p = Printer { lines: Lines::new(source), prev: None };
    let mut after_block = false;
    for item in file.into_inner() {
        let rule = item.as_rule();
        if rule == Rule::EOI {
            break;
        }
        let block = matches!(rule, Rule::rule_decl | Rule::stencil);
        p.lines.break_line(0, CONTINUE);
        p.lines.between(item.as_span().start(), after_block, block)?;
        match rule {
            Rule::rule_decl => p.rule(item)?,
            Rule::stencil => p.stencil(item)?,
            _ => {
                p.lines.param = matches!(rule, Rule::param | Rule::override_decl);
                p.inline(item)?;
                p.lines.param = false;
            }
        }
        after_block = block;
    }
    p.lines.break_line(0, CONTINUE);
    p.lines.between(source.len(), after_block, false)?;
    Ok(p.lines.finish())
}

/// A token and the rule it stands in, which decide the spaces around it.
#[derive(Clone, Copy)]
struct Tok {
    rule: Rule,
    parent: Rule,
}

struct Printer<'s> {
    lines: Lines<'s>,
    prev: Option<Tok>,
}

impl Printer<'_> {
    /// `rule NAME ... {`, each clause on a line of its own, `}`.
    fn rule(&mut self, rule: Pair<'_, Rule>) -> Result<(), FmtError> {
        for child in rule.into_inner() {
            match child.as_rule() {
                Rule::at_clause | Rule::for_clause => {
                    self.lines.break_line(INDENT, INDENT + CONTINUE);
                    self.inline(child)?;
                }
                Rule::when_clause | Rule::then_clause => {
                    self.lines.break_line(INDENT, INDENT + CONTINUE);
                    self.condition(child)?;
                }
                Rule::rbrace => self.close(&child, Rule::rule_decl)?,
                _ => self.node(child, Rule::rule_decl)?,
            }
        }
        Ok(())
    }

    /// `stencil NAME {`, each row on a line of its own and as written, `}`.
    fn stencil(&mut self, stencil: Pair<'_, Rule>) -> Result<(), FmtError> {
        for child in stencil.into_inner() {
            match child.as_rule() {
                Rule::stencil_row => {
                    self.lines.break_line(INDENT, INDENT + CONTINUE);
                    self.leaf(&child, Rule::stencil)?;
                }
                Rule::rbrace => self.close(&child, Rule::stencil)?,
                _ => self.node(child, Rule::stencil)?,
            }
        }
        Ok(())
    }

    /// The `}` of a block, on a line of its own; comment lines before it stay indented inside.
    fn close(&mut self, brace: &Pair<'_, Rule>, parent: Rule) -> Result<(), FmtError> {
        self.lines.break_line(INDENT, INDENT + CONTINUE);
        self.lines.comments(brace.as_span().start())?;
        self.lines.break_line(0, CONTINUE);
        self.leaf(brace, parent)
    }

    /// `when EXPR` or `then EXPR`: a line break written at an `and` or `or`
    /// of the expression's top level is kept, the operator starting the line.
    fn condition(&mut self, clause: Pair<'_, Rule>) -> Result<(), FmtError> {
        let parent = clause.as_rule();
        for child in clause.into_inner() {
            if child.as_rule() != Rule::expr {
                self.node(child, parent)?;
                continue;
            }
            let mut operands = child.into_inner().peekable();
            while let Some(operand) = operands.next() {
                match operand.as_rule() {
                    Rule::kw_or => self.operator(&operand, Rule::expr, operands.peek(), OR_INDENT)?,
                    Rule::conj => self.conjunction(operand)?,
                    _ => self.node(operand, Rule::expr)?,
                }
            }
        }
        Ok(())
    }

    /// The operands of a clause's top-level `and`s.
    fn conjunction(&mut self, conj: Pair<'_, Rule>) -> Result<(), FmtError> {
        let mut factors = conj.into_inner().peekable();
        while let Some(factor) = factors.next() {
            if factor.as_rule() == Rule::kw_and {
                self.operator(&factor, Rule::conj, factors.peek(), AND_INDENT)?;
            } else {
                self.node(factor, Rule::conj)?;
            }
        }
        Ok(())
    }

    /// `and` or `or` between two operands, starting a line at `indent` if a line ended before or after it.
    fn operator(
        &mut self,
        op: &Pair<'_, Rule>,
        parent: Rule,
        next: Option<&Pair<'_, Rule>>,
        indent: usize,
    ) -> Result<(), FmtError> {
        let (start, end) = (op.as_span().start(), op.as_span().end());
        let next = next.map_or(end, |n| n.as_span().start());
        if self.lines.newline_before(start) || self.lines.newline_in(end, next) {
            self.lines.break_line(indent, INDENT + CONTINUE);
        }
        self.leaf(op, parent)
    }

    /// The tokens of `pair` on the current line.
    fn inline(&mut self, pair: Pair<'_, Rule>) -> Result<(), FmtError> {
        let parent = pair.as_rule();
        for child in pair.into_inner() {
            self.node(child, parent)?;
        }
        Ok(())
    }

    fn node(&mut self, pair: Pair<'_, Rule>, parent: Rule) -> Result<(), FmtError> {
        // Quoted text is one token: a stencil row or a path is copied as written.
        if matches!(pair.as_rule(), Rule::stencil_row | Rule::include_path)
            || pair.clone().into_inner().next().is_none()
        {
            self.leaf(&pair, parent)
        } else {
            self.inline(pair)
        }
    }

    fn leaf(&mut self, pair: &Pair<'_, Rule>, parent: Rule) -> Result<(), FmtError> {
        let tok = Tok { rule: pair.as_rule(), parent };
        let spaced = self.prev.is_some_and(|prev| spaced(prev, tok));
        self.lines.token(pair.as_span().start(), pair.as_span().end(), spaced)?;
        self.prev = Some(tok);
        Ok(())
    }
}

/// Whether a space stands between two tokens on a line: everywhere except
/// inside brackets (`(1, 0)`, `{unknown, conflict}`), before `,` and `:`,
/// around `.` and `..` (`p.L`, `3..10`), after a unary minus, and between a
/// function's name and its `(` (`moore(1)`, `count(...)`, `fused(here)`).
fn spaced(prev: Tok, next: Tok) -> bool {
    use Rule::*;
    let tight_after =
        matches!(prev.rule, lparen | dot | range_op | neg_op) || (prev.rule, prev.parent) == (lbrace, state_set);
    let tight_before = matches!(next.rule, rparen | comma | colon | dot | range_op)
        || (next.rule, next.parent) == (rbrace, state_set)
        || (next.rule == lparen
            && matches!(next.parent, count | quantified | view | mass_ref | size | window_end | shape));
    !(tight_after || tight_before)
}
