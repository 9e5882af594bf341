//! The formatted text as rows: code lines, each with the comment that trails
//! it, comment lines and blank lines. The walk adds tokens and says where
//! lines break; the comments found between tokens are placed here.

use super::gaps::{self, Comment};
use super::FmtError;

/// Spaces between the longest line of a group and the group's trailing comments.
const COMMENT_GAP: usize = 3;

enum Row {
    Code(Code),
    Comment { indent: usize, text: String },
    Blank,
}

struct Code {
    indent: usize,
    text: String,
    comment: Option<String>,
    /// A line of a parameter declaration: a block of them puts its comments in one column.
    param: bool,
}

impl Code {
    fn width(&self) -> usize {
        self.indent + self.text.chars().count()
    }
}

pub(super) struct Lines<'s> {
    source: &'s str,
    rows: Vec<Row>,
    /// Whether the next token goes on the last row.
    open: bool,
    /// The indentation of the next row opened.
    indent: usize,
    /// Where a comment inside a construct moves the rest of the construct.
    cont: usize,
    /// Where the last token (or the last gap read) ends.
    end: usize,
    /// Whether a token was added (before the first, no comment trails anything).
    started: bool,
    /// Whether the rows opened now belong to a parameter declaration.
    pub param: bool,
}

impl<'s> Lines<'s> {
    pub fn new(source: &'s str) -> Lines<'s> {
        Lines { source, rows: Vec::new(), open: false, indent: 0, cont: 0, end: 0, started: false, param: false }
    }

    /// The next token starts a line at `indent`; a comment before the construct ends moves the rest to `cont`.
    pub fn break_line(&mut self, indent: usize, cont: usize) {
        self.open = false;
        self.indent = indent;
        self.cont = cont;
    }

    /// Whether the text from the last token to `to` ends a line.
    pub fn newline_before(&self, to: usize) -> bool {
        self.newline_in(self.end, to)
    }

    /// Whether the source text from `from` to `to` ends a line.
    pub fn newline_in(&self, from: usize, to: usize) -> bool {
        self.source.get(from..to).is_some_and(|t| t.contains('\n'))
    }

    /// Adds the token at `start..end` after the comments before it, behind a space if `spaced` and the line goes on.
    pub fn token(&mut self, start: usize, end: usize, spaced: bool) -> Result<(), FmtError> {
        self.comments(start)?;
        let text = self.source.get(start..end).ok_or(FmtError::Internal)?;
        match self.rows.last_mut() {
            Some(Row::Code(line)) if self.open => {
                if spaced {
                    line.text.push(' ');
                }
                line.text.push_str(text);
            }
            _ => {
                let line = Code { indent: self.indent, text: text.to_string(), comment: None, param: self.param };
                self.rows.push(Row::Code(line));
                self.open = true;
            }
        }
        self.end = end;
        self.started = true;
        Ok(())
    }

    /// The comments from the last token to `to`, inside a declaration: blank lines there are dropped.
    pub fn comments(&mut self, to: usize) -> Result<(), FmtError> {
        let gap = self.gap(to)?;
        for c in self.trailing(&gap.comments)? {
            if self.open {
                self.open = false;
                self.indent = self.cont;
            }
            self.rows.push(Row::Comment { indent: self.indent, text: c.text.to_string() });
        }
        Ok(())
    }

    /// The comments from the last declaration to the next one at `to` (or to the end).
    /// A blank line written there is kept (one of several); a rule or stencil
    /// (`after_block`, `before_block`) always has one before and after it,
    /// above the comment lines that lead into it.
    pub fn between(&mut self, to: usize, after_block: bool, before_block: bool) -> Result<(), FmtError> {
        let gap = self.gap(to)?;
        let own = self.trailing(&gap.comments)?;
        // blank[i]: a blank line before own comment i, or (last) before the declaration.
        let mut blank: Vec<bool> = own.iter().map(|c| c.newlines_before > 1).chain([gap.newlines_after > 1]).collect();
        if after_block {
            blank[0] = true;
        }
        if before_block {
            let mut lead = own.len();
            while lead > 0 && !blank[lead] {
                lead -= 1;
            }
            blank[lead] = true;
        }
        for (i, c) in own.iter().enumerate() {
            if blank[i] {
                self.blank();
            }
            self.rows.push(Row::Comment { indent: 0, text: c.text.to_string() });
        }
        if blank[own.len()] {
            self.blank();
        }
        Ok(())
    }

    /// The gap from the last token to `to`, read.
    fn gap(&mut self, to: usize) -> Result<gaps::Gap<'s>, FmtError> {
        let gap = gaps::scan(self.source.get(self.end..to).ok_or(FmtError::Internal)?)?;
        self.end = to;
        Ok(gap)
    }

    /// Puts a comment on the line of the token before it, if it was there, and returns the comments on lines of their own.
    fn trailing<'g>(&mut self, comments: &'g [Comment<'s>]) -> Result<&'g [Comment<'s>], FmtError> {
        let Some((first, rest)) = comments.split_first() else { return Ok(comments) };
        if !self.started || first.newlines_before > 0 {
            return Ok(comments);
        }
        let line = self.rows.iter_mut().rev().find_map(|r| match r {
            Row::Code(line) => Some(line),
            _ => None,
        });
        match line {
            Some(line) if line.comment.is_none() => line.comment = Some(first.text.to_string()),
            _ => return Err(FmtError::Internal),
        }
        // The comment ends the line: the rest of the construct goes on below.
        if self.open {
            self.open = false;
            self.indent = self.cont;
        }
        Ok(rest)
    }

    fn blank(&mut self) {
        if !matches!(self.rows.last(), None | Some(Row::Blank)) {
            self.rows.push(Row::Blank);
        }
    }

    /// The text: trailing comments aligned, one line end after the last line.
    pub fn finish(mut self) -> String {
        while matches!(self.rows.last(), Some(Row::Blank)) {
            self.rows.pop();
        }
        let columns = comment_columns(&self.rows);
        let mut out = String::new();
        for (row, column) in self.rows.iter().zip(columns) {
            match row {
                Row::Code(line) => {
                    push_indented(&mut out, line.indent, &line.text);
                    if let Some(comment) = &line.comment {
                        out.extend(std::iter::repeat_n(' ', column.saturating_sub(line.width()).max(1)));
                        out.push_str(comment);
                    }
                }
                Row::Comment { indent, text } => push_indented(&mut out, *indent, text),
                Row::Blank => {}
            }
            out.push('\n');
        }
        out
    }
}

fn push_indented(out: &mut String, indent: usize, text: &str) {
    out.extend(std::iter::repeat_n(' ', indent));
    out.push_str(text);
}

/// The column of each row's trailing comment. The comments of consecutive
/// lines share one column, three spaces after the longest of those lines; in
/// a block of parameter declarations (not parted by a blank line) every line
/// counts, commented or not, so the block's comments stand in one column.
fn comment_columns(rows: &[Row]) -> Vec<usize> {
    let mut columns = vec![0; rows.len()];
    let param = |r: &Row| matches!(r, Row::Code(c) if c.param);
    let commented = |r: &Row| matches!(r, Row::Code(c) if !c.param && c.comment.is_some());
    let mut start = 0;
    while start < rows.len() {
        let mut end = start + 1;
        if param(&rows[start]) {
            // Comment lines do not part a block: a declaration commented out stays inside it.
            while end < rows.len() && (param(&rows[end]) || matches!(rows[end], Row::Comment { .. })) {
                end += 1;
            }
        } else if commented(&rows[start]) {
            while end < rows.len() && commented(&rows[end]) {
                end += 1;
            }
        } else {
            start = end;
            continue;
        }
        let width = rows[start..end]
            .iter()
            .filter_map(|r| match r {
                Row::Code(c) => Some(c.width()),
                _ => None,
            })
            .max()
            .unwrap_or(0);
        columns[start..end].fill(width + COMMENT_GAP);
        start = end;
    }
    columns
}
