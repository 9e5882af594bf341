//! A scan before parsing that rejects nesting deep enough to overflow the
//! stack of the recursive parser, builder and checker (`((((...` or
//! `not not not ...` by the thousand), so that no input can crash them.

use super::ParseError;

/// Deepest nesting of parentheses and braces.
pub const MAX_BRACKETS: usize = 32;
/// Longest run of `not` without parentheses.
pub const MAX_NOTS: usize = 8;
/// Longest run of unary `-` (`- - - 1`), which the grammar parses recursively.
pub const MAX_MINUSES: usize = 8;
/// Most operands of one chain of `+ - * /` at one level of parentheses (the tree folds to the left, and the
/// checker recurses down it: with [`MAX_BRACKETS`] this bounds every arithmetic tree's depth).
pub const MAX_OPERANDS: usize = 64;
/// Most `except` in one file (each is one level of a left-nested pattern).
pub const MAX_EXCEPTS: usize = 256;

pub(super) fn check(source: &str) -> Result<(), ParseError> {
    let too_deep = |what, limit, at: usize, len: usize| ParseError::TooDeep { what, limit, span: (at, len).into() };
    let (mut depth, mut nots, mut excepts, mut minuses) = (0usize, 0usize, 0usize, 0usize);
    let mut chars = source.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        if c != '-' && !c.is_whitespace() {
            minuses = 0;
        }
        match c {
            '#' => while chars.next_if(|&(_, c)| c != '\n').is_some() {},
            '"' => {
                while chars.next_if(|&(_, c)| c != '"' && c != '\n').is_some() {}
                chars.next_if(|&(_, c)| c == '"');
                nots = 0;
            }
            '(' | '{' => {
                depth += 1;
                nots = 0;
                if depth > MAX_BRACKETS {
                    return Err(too_deep("brackets", MAX_BRACKETS, i, 1));
                }
            }
            ')' | '}' => {
                depth = depth.saturating_sub(1);
                nots = 0;
            }
            c if c.is_alphanumeric() || c == '_' => {
                let mut end = i + c.len_utf8();
                while let Some((j, d)) = chars.next_if(|&(_, d)| d.is_alphanumeric() || d == '_') {
                    end = j + d.len_utf8();
                }
                match &source[i..end] {
                    "not" => {
                        nots += 1;
                        if nots > MAX_NOTS {
                            return Err(too_deep("`not`s", MAX_NOTS, i, 3));
                        }
                    }
                    "except" => {
                        nots = 0;
                        excepts += 1;
                        if excepts > MAX_EXCEPTS {
                            return Err(too_deep("`except`s", MAX_EXCEPTS, i, 6));
                        }
                    }
                    _ => nots = 0,
                }
            }
            '-' => {
                nots = 0;
                minuses += 1;
                if minuses > MAX_MINUSES {
                    return Err(too_deep("`-`s", MAX_MINUSES, i, 1));
                }
            }
            c if c.is_whitespace() => {}
            _ => nots = 0,
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let parens = format!("rule r weight 1 {{ then {}true{} }}", "(".repeat(5000), ")".repeat(5000));
        assert!(matches!(check(&parens), Err(ParseError::TooDeep { .. })));
        let nots = format!("rule r weight 1 {{ then {}true }}", "not ".repeat(5000));
        assert!(matches!(check(&nots), Err(ParseError::TooDeep { .. })));
        assert!(check("rule r weight 1 { then not not (not true) } # ((((((((((((((((((((((((((((((((((").is_ok());
        let minuses = format!("param a: int = {}1", "- ".repeat(5000));
        assert!(matches!(check(&minuses), Err(ParseError::TooDeep { what: "`-`s", .. })));
        assert!(check("param a: int = 1 - -1 - - 2 # - - - - - - - - - - -").is_ok());
        assert!(check("stencil s { \"((((((((((((((((((((((((((((((((((((\" }").is_ok());
    }
}
