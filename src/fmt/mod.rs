//! `gridlore fmt`: the one canonical layout of a `.rules` program
//! (docs/LANGUAGE.md, "Layout").
//!
//! The layout is laid from pest's concrete tree rather than the AST, which
//! keeps the meaning but drops parentheses and how literals were spelt.
//! The grammar drops blanks and comments, so the comments are read back
//! from the text between consecutive tokens and put where they were: after
//! the token they followed on its line, or on a line of their own before the
//! next token.

mod gaps;
mod layout;
mod lines;

use crate::parse::{self, ParseError};
use miette::Diagnostic;
use thiserror::Error;

/// Why a text was not formatted.
#[derive(Clone, Debug, PartialEq, Eq, Error, Diagnostic)]
pub enum FmtError {
    /// The text is not a program: its syntax errors, as `gridlore check` reports them.
    #[error("{} syntax error(s) in the rule program", .0.len())]
    #[diagnostic(code(gridlore::parse::failed))]
    Syntax(#[related] Vec<ParseError>),
    /// A bug: the layout would have changed a token or a comment, so it is not returned.
    #[error("internal error: formatting would change the program's tokens or comments")]
    #[diagnostic(
        code(gridlore::fmt::internal),
        help("this is a bug in gridlore; please report it with the rules file (which was left as it was)")
    )]
    Internal,
}

/// `source` in the canonical layout. Formatting a formatted text gives it back unchanged.
///
/// # Errors
/// [`FmtError::Syntax`] with every syntax error when `source` does not parse (the
/// errors `check` reports); [`FmtError::Internal`] for a bug of the formatter.
pub fn format_source(source: &str) -> Result<String, FmtError> {
    let tree = parse::concrete_tree(source).map_err(|_| FmtError::Syntax(parse::syntax_errors(source, 0)))?;
    let formatted = layout::layout(tree.clone(), source)?;
    // Only blanks may change: the same tokens and comments in the same order, or the text is refused.
    let again = parse::concrete_tree(&formatted).map_err(|_| FmtError::Internal)?;
    if gaps::kept(tree, source)? != gaps::kept(again, &formatted)? {
        return Err(FmtError::Internal);
    }
    Ok(formatted)
}

#[cfg(test)]
mod tests;
