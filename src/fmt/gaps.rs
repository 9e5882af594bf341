//! The text between two tokens, which holds only blanks and comments: the
//! grammar drops both, so this is where the formatter finds the comments.

use super::FmtError;
use crate::parse::Rule;
use pest::iterators::Pair;

/// A comment: from `#` to the end of its line, trailing blanks dropped.
pub(super) struct Comment<'s> {
    pub text: &'s str,
    /// Line ends between the previous token or comment and this comment.
    pub newlines_before: usize,
}

/// What lies between two tokens.
pub(super) struct Gap<'s> {
    pub comments: Vec<Comment<'s>>,
    /// Line ends between the last comment (or the previous token) and the next token.
    pub newlines_after: usize,
}

/// The comments of `text`, which must hold nothing but blanks and comments.
pub(super) fn scan(text: &str) -> Result<Gap<'_>, FmtError> {
    let mut comments = Vec::new();
    let mut newlines = 0;
    let mut at = 0;
    while let Some(c) = text[at..].chars().next() {
        match c {
            '\n' => {
                newlines += 1;
                at += 1;
            }
            ' ' | '\t' | '\r' => at += 1,
            '#' => {
                let end = text[at..].find('\n').map_or(text.len(), |n| at + n);
                comments.push(Comment { text: text[at..end].trim_end(), newlines_before: newlines });
                newlines = 0;
                at = end;
            }
            // A token the walk did not visit: never lose it by calling it a blank.
            _ => return Err(FmtError::Internal),
        }
    }
    Ok(Gap { comments, newlines_after: newlines })
}

/// What formatting keeps: every token (its grammar rule and text) and every comment, in order.
#[derive(PartialEq)]
pub(super) struct Kept<'s> {
    tokens: Vec<(Rule, &'s str)>,
    comments: Vec<&'s str>,
}

/// The tokens and comments of `source`, whose tree is `tree`.
pub(super) fn kept<'s>(tree: Pair<'s, Rule>, source: &'s str) -> Result<Kept<'s>, FmtError> {
    let mut kept = Kept { tokens: Vec::new(), comments: Vec::new() };
    let mut end = 0;
    for pair in tree.into_inner().flatten().filter(|p| p.clone().into_inner().next().is_none()) {
        let span = pair.as_span();
        let gap = scan(source.get(end..span.start()).ok_or(FmtError::Internal)?)?;
        kept.comments.extend(gap.comments.iter().map(|c| c.text));
        kept.tokens.push((pair.as_rule(), pair.as_str()));
        end = end.max(span.end());
    }
    let gap = scan(source.get(end..).ok_or(FmtError::Internal)?)?;
    kept.comments.extend(gap.comments.iter().map(|c| c.text));
    Ok(kept)
}
