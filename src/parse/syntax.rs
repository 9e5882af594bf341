//! The pest grammar and the translation of pest's errors into [`ParseError`].

use super::ParseError;
use crate::diag::suggest;

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/rules.pest"]
pub(super) struct Grammar;

/// Keywords and punctuation: children a builder skips.
pub(super) fn is_token(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::kw_param
            | Rule::kw_stencil
            | Rule::kw_rule
            | Rule::kw_weight
            | Rule::kw_hard
            | Rule::kw_at
            | Rule::kw_for
            | Rule::kw_some
            | Rule::kw_in
            | Rule::kw_when
            | Rule::kw_then
            | Rule::kw_or
            | Rule::kw_and
            | Rule::kw_not
            | Rule::kw_true
            | Rule::kw_false
            | Rule::kw_is
            | Rule::kw_fused
            | Rule::kw_cell
            | Rule::kw_count
            | Rule::kw_all
            | Rule::kw_any
            | Rule::kw_here
            | Rule::kw_except
            | Rule::kw_on
            | Rule::size_kw
            | Rule::around_kw
            | Rule::max_kw
            | Rule::include_kw
            | Rule::revise_kw
            | Rule::override_kw
            | Rule::colon
            | Rule::comma
            | Rule::equals
            | Rule::dot
            | Rule::lbrace
            | Rule::rbrace
            | Rule::lparen
            | Rule::rparen
            | Rule::quote
            | Rule::at_op
    )
}

/// How a rule reads in "expected ..." messages.
fn describe(rule: Rule) -> &'static str {
    match rule {
        Rule::kw_param => "`param`",
        Rule::kw_stencil => "`stencil`",
        Rule::kw_rule => "`rule`",
        Rule::kw_weight => "`weight`",
        Rule::kw_hard => "`hard`",
        Rule::kw_at => "`at`",
        Rule::kw_for => "`for`",
        Rule::kw_some => "`some`",
        Rule::kw_in => "`in`",
        Rule::kw_when => "`when`",
        Rule::kw_then => "`then`",
        Rule::kw_or => "`or`",
        Rule::kw_and => "`and`",
        Rule::kw_not => "`not`",
        Rule::kw_true => "`true`",
        Rule::kw_false => "`false`",
        Rule::kw_is => "`is`",
        Rule::kw_fused => "`fused`",
        Rule::kw_cell => "`cell`",
        Rule::kw_count => "`count`",
        Rule::kw_all => "`all`",
        Rule::kw_any => "`any`",
        Rule::kw_here => "`here`",
        Rule::kw_except => "`except`",
        Rule::kw_on => "`on`",
        Rule::each_kw => "`each`",
        Rule::size_kw | Rule::size => "`size(r)`",
        Rule::around_kw | Rule::around => "`around`",
        Rule::max_kw | Rule::arg_max => "`max N`",
        Rule::plus => "`+`",
        Rule::arg_range | Rule::range_op => "a range `A..B`",
        Rule::include_kw | Rule::include => "`include`",
        Rule::revise_kw | Rule::revise_decl => "`revise`",
        Rule::param_range => "a range `in LOW..HIGH`",
        Rule::override_kw | Rule::override_decl => "`override param`",
        Rule::include_path | Rule::path_text => "a quoted path",
        Rule::position => "a cell (`here`, a variable, `first(w)`, `here + (dx, dy)`)",
        Rule::comparison => "a comparison",
        Rule::sum | Rule::sum_term | Rule::sum_factor => "an integer expression",
        Rule::colon => "`:`",
        Rule::comma => "`,`",
        Rule::equals => "`=`",
        Rule::dot => "`.`",
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::lparen => "`(`",
        Rule::rparen => "`)`",
        Rule::quote => "`\"`",
        Rule::cmp => "a comparison (`>=`, `>`, `<=`, `<`, `==`, `!=`)",
        Rule::name | Rule::state_word => "a name",
        Rule::type_name => "a type (`int`, `ratio`, `weight`)",
        Rule::integer | Rule::signed | Rule::arith_int => "an integer",
        Rule::arith | Rule::arith_term | Rule::arith_factor => "an integer expression",
        Rule::add_op | Rule::mul_op | Rule::neg_op => "an operator (`+`, `-`, `*`, `/`)",
        Rule::literal | Rule::percent | Rule::fraction | Rule::decimal | Rule::bound_ratio => "a number",
        Rule::EOI => "end of file",
        Rule::param | Rule::stencil | Rule::rule_decl | Rule::file => "a declaration",
        Rule::expr
        | Rule::conj
        | Rule::negation
        | Rule::boolean
        | Rule::count
        | Rule::quantified
        | Rule::quantifier
        | Rule::test
        | Rule::view
        | Rule::view_kind => "an expression",
        Rule::window_end | Rule::window_end_kind => "`first(w)` or `last(w)`",
        Rule::domain | Rule::shape | Rule::group | Rule::here => "a pattern or family",
        Rule::states | Rule::state_set => "a state",
        Rule::stencil_row | Rule::row_text => "a stencil row",
        Rule::hard | Rule::weighted => "`weight` or `hard`",
        Rule::priority | Rule::at_op => "a priority `@ LEVEL`",
        Rule::mass_test | Rule::mass_kind | Rule::mass_ref => "an expression",
        Rule::at_clause | Rule::for_clause | Rule::when_clause | Rule::then_clause => "a clause",
        Rule::arg | Rule::placement_on => "an argument",
        Rule::shift | Rule::offset => "an offset",
        Rule::group_name => "a group character",
        Rule::negated => "`not`",
        Rule::literal_only => "a number",
        Rule::item => "a declaration",
        Rule::unary | Rule::primary => "an expression",
        Rule::domain_term => "a pattern or family",
        Rule::ident_char | Rule::keyword | Rule::WHITESPACE | Rule::COMMENT => "a token",
    }
}

/// "expected `:` or `,`, found `x`", with a keyword suggestion when one is close.
pub(super) fn syntax_error(e: &pest::error::Error<Rule>, source: &str) -> ParseError {
    let offset = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    let mut expected: Vec<&'static str> = match &e.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => positives.iter().map(|r| describe(*r)).collect(),
        pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
    };
    // Several ways to start an expression read as one.
    if expected.contains(&"an expression") {
        expected.retain(|d| {
            !matches!(
                *d,
                "`not`"
                    | "`(`"
                    | "`true`"
                    | "`false`"
                    | "`count`"
                    | "`all`"
                    | "`any`"
                    | "`some`"
                    | "`fused`"
                    | "`cell`"
            )
        });
    }
    expected.sort_unstable();
    expected.dedup();
    let expected_text = match expected.as_slice() {
        [] => "something else".to_string(),
        [one] => (*one).to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    };
    let (found, len) = found_at(source, offset);
    let help = suggest_keyword(&found, &expected);
    ParseError::Syntax { expected: expected_text, found: found_text(&found), span: (offset, len).into(), help }
}

/// The word or character at `offset`, and its length in bytes.
fn found_at(source: &str, offset: usize) -> (String, usize) {
    let rest = source.get(offset..).unwrap_or("");
    let mut chars = rest.char_indices();
    match chars.next() {
        None => (String::new(), 0),
        Some((_, c)) if c.is_alphanumeric() || c == '_' => {
            let end =
                rest.char_indices().find(|(_, c)| !(c.is_alphanumeric() || *c == '_')).map_or(rest.len(), |(i, _)| i);
            (rest[..end].to_string(), end)
        }
        Some((_, c)) => (c.to_string(), c.len_utf8()),
    }
}

/// The longest word a message quotes whole: a longer one is cut (a 50 MB "word" is not echoed back).
const QUOTED_CHARS: usize = 40;

fn found_text(found: &str) -> String {
    match found {
        "" => "end of file".to_string(),
        "\n" | "\r" => "end of line".to_string(),
        "`" => "a backtick".to_string(),
        other if other.chars().nth(QUOTED_CHARS).is_some() => {
            let cut: String = other.chars().take(QUOTED_CHARS).collect();
            format!("`{cut}…` (a word of {} characters)", other.chars().count())
        }
        other => format!("`{other}`"),
    }
}

fn suggest_keyword(found: &str, expected: &[&str]) -> Option<String> {
    if !found.chars().next().is_some_and(char::is_alphabetic) || found.chars().nth(QUOTED_CHARS).is_some() {
        return None;
    }
    let keywords: Vec<&str> = expected
        .iter()
        .filter_map(|d| d.strip_prefix('`')?.strip_suffix('`'))
        .filter(|k| k.chars().all(char::is_alphabetic))
        .collect();
    suggest::closest(found, keywords.iter().copied()).map(|k| format!("did you mean `{k}`?"))
}
