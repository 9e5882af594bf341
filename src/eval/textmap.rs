//! The text `.map` format (SEMANTICS §2), minimal, for the evaluation tools.
//!
//! Stop-gap until `gridlore::format` lands on main: then `parse`/`to_text`
//! give way to `format::parse_text_map`/`format::to_text_map` and this file
//! is deleted.

use crate::map::{CategoricalMap, State};

/// A problem in a text map, with its 1-based line and column.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TextMapError {
    #[error("line {line}, column {column}: unexpected character `{found}` (expected one of `.` `#` `?` `!`)")]
    BadChar { line: usize, column: usize, found: char },
    #[error("line {line}: row has {found} cells, the first row has {expected}")]
    RaggedRow { line: usize, found: usize, expected: usize },
    #[error("the map has no rows")]
    NoRows,
}

/// Parses a `.map` text: rows top-down, `;` comment lines, equal row lengths.
pub fn parse(text: &str) -> Result<CategoricalMap, TextMapError> {
    let mut rows: Vec<Vec<State>> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.strip_suffix('\r').unwrap_or(line);
        if line.starts_with(';') || line.trim().is_empty() {
            continue;
        }
        let row = line
            .chars()
            .enumerate()
            .map(|(j, ch)| State::from_char(ch).ok_or(TextMapError::BadChar { line: i + 1, column: j + 1, found: ch }))
            .collect::<Result<Vec<State>, _>>()?;
        if let Some(first) = rows.first() {
            if first.len() != row.len() {
                return Err(TextMapError::RaggedRow { line: i + 1, found: row.len(), expected: first.len() });
            }
        }
        rows.push(row);
    }
    let width = rows.first().map(Vec::len).ok_or(TextMapError::NoRows)?;
    let height = rows.len();
    // Files are top-down, grids bottom-up.
    let cells: Vec<State> = rows.into_iter().rev().flatten().collect();
    CategoricalMap::from_cells(width as u32, height as u32, cells).ok_or(TextMapError::NoRows)
}

/// Writes a map as `.map` text, rows top-down, one line per row.
pub fn to_text(map: &CategoricalMap) -> String {
    let mut s = String::with_capacity((map.width() as usize + 1) * map.height() as usize);
    for y in (0..map.height()).rev() {
        s.extend(map.row(y).iter().map(|c| c.to_char()));
        s.push('\n');
    }
    s
}
