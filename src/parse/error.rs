//! Errors of the parse stage. `parse` stops at the first syntax error; `syntax_errors` resumes at each next declaration.

use miette::{Diagnostic, SourceSpan};
use thiserror::Error;

/// A syntax error, or input the parser refuses; parsing stops at the first.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq, Eq)]
pub enum ParseError {
    /// The text does not follow the grammar.
    #[error("expected {expected}, found {found}")]
    #[diagnostic(code(gridlore::parse::syntax))]
    Syntax {
        /// What the grammar allows here, in words, such as "`:` or `,`".
        expected: String,
        /// What the text has here: a quoted word or character, `end of file` or `end of line`.
        found: String,
        /// Where the unexpected text starts.
        #[label("expected {expected} here")]
        span: SourceSpan,
        /// The suggestion shown under the message: a keyword close to the word found, if any.
        #[help]
        help: Option<String>,
    },

    /// A number does not fit into 64 bits.
    #[error("number `{text}` is too large")]
    #[diagnostic(
        code(gridlore::parse::number_too_large),
        help("numbers must stay below 2^64; ratios need at most 18 digits")
    )]
    NumberTooLarge {
        /// The number as written.
        text: String,
        /// Where the number is written.
        #[label("too large")]
        span: SourceSpan,
    },

    /// Nesting deep enough to exhaust the stack of a recursive parser.
    #[error("{what} nest too deeply")]
    #[diagnostic(
        code(gridlore::parse::too_deep),
        help("at most {limit} levels are allowed; split the rule or simplify the expression")
    )]
    TooDeep {
        /// What nests too deeply: `brackets`, `` `not`s `` or `` `except`s ``.
        what: &'static str,
        /// The limit: brackets deep, `not`s in a row, or `except`s in the file.
        limit: usize,
        /// The bracket or keyword past the limit.
        #[label("too deep here")]
        span: SourceSpan,
    },

    /// A chain of arithmetic longer than the checker's recursion allows: `1 + 1 + 1 + ...` by the thousand.
    #[error("an arithmetic chain of more than {limit} operands")]
    #[diagnostic(
        code(gridlore::parse::chain_too_long),
        help("at most {limit} operands may be joined by `+`, `-`, `*` or `/` at one level; give parts of the sum names with `param`")
    )]
    ChainTooLong {
        /// The most operands one chain may join.
        limit: usize,
        /// The operator past the limit.
        #[label("operand {} starts here", limit + 1)]
        span: SourceSpan,
    },

    /// An internal bug: the grammar produced a tree the builder does not expect.
    #[error("internal error: the parser built an unexpected tree at `{rule}`")]
    #[diagnostic(
        code(gridlore::parse::internal),
        help("this is a bug in gridlore; please report it with the rules file")
    )]
    Internal {
        /// The grammar rule whose tree was unexpected.
        rule: String,
        /// Where that rule matched.
        #[label("here")]
        span: SourceSpan,
    },
}

impl ParseError {
    /// The error with its span moved `by` bytes later.
    pub fn shifted(self, by: usize) -> ParseError {
        let shift = |s: SourceSpan| SourceSpan::new((s.offset() + by).into(), s.len());
        match self {
            ParseError::Syntax { expected, found, span, help } => {
                ParseError::Syntax { expected, found, span: shift(span), help }
            }
            ParseError::NumberTooLarge { text, span } => ParseError::NumberTooLarge { text, span: shift(span) },
            ParseError::TooDeep { what, limit, span } => ParseError::TooDeep { what, limit, span: shift(span) },
            ParseError::ChainTooLong { limit, span } => ParseError::ChainTooLong { limit, span: shift(span) },
            ParseError::Internal { rule, span } => ParseError::Internal { rule, span: shift(span) },
        }
    }

    /// The byte offset the error points at.
    pub fn offset(&self) -> usize {
        match self {
            ParseError::Syntax { span, .. }
            | ParseError::NumberTooLarge { span, .. }
            | ParseError::TooDeep { span, .. }
            | ParseError::ChainTooLong { span, .. }
            | ParseError::Internal { span, .. } => span.offset(),
        }
    }
}
