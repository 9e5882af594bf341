//! Errors of the parse stage. Parsing stops at the first syntax error.

use miette::{Diagnostic, SourceSpan};
use thiserror::Error;

#[derive(Clone, Debug, Error, Diagnostic, PartialEq, Eq)]
pub enum ParseError {
    /// The text does not follow the grammar.
    #[error("expected {expected}, found {found}")]
    #[diagnostic(code(gridlore::parse::syntax))]
    Syntax {
        expected: String,
        found: String,
        #[label("expected {expected} here")]
        span: SourceSpan,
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
        text: String,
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
        what: &'static str,
        limit: usize,
        #[label("too deep here")]
        span: SourceSpan,
    },

    /// An internal bug: the grammar produced a tree the builder does not expect.
    #[error("internal error: the parser built an unexpected tree at `{rule}`")]
    #[diagnostic(
        code(gridlore::parse::internal),
        help("this is a bug in gridlore; please report it with the rules file")
    )]
    Internal {
        rule: String,
        #[label("here")]
        span: SourceSpan,
    },
}

impl ParseError {
    /// The byte offset the error points at.
    pub fn offset(&self) -> usize {
        match self {
            ParseError::Syntax { span, .. }
            | ParseError::NumberTooLarge { span, .. }
            | ParseError::TooDeep { span, .. }
            | ParseError::Internal { span, .. } => span.offset(),
        }
    }
}
