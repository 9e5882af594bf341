//! The text `.map` format: one line per row, top row (y = h−1) first, one
//! character per cell (`.` e, `#` o, `?` Θ, `!` ∅); lines starting with `;` are
//! comments. CRLF line ends and a UTF-8 byte order mark are accepted.

use super::error::{FormatError, TextError, TextProblem};
use crate::map::{CategoricalMap, Grid, State};
use miette::NamedSource;
use std::path::Path;

/// The name given to text that comes from no file.
const INLINE: &str = "<text>";

/// Reads a `.map` file.
///
/// # Errors
/// Those of [`super::read_text`]; [`FormatError::Text`] with line and column for an unknown cell character
/// ([`TextProblem::UnknownChar`]) or a ragged row ([`TextProblem::RaggedRow`]); [`FormatError::EmptyMap`] for no cells.
pub fn read(path: &Path) -> Result<CategoricalMap, FormatError> {
    let text = super::read_text(path)?;
    parse(&text, path)
}

/// Parses `.map` text that comes from no file.
///
/// # Errors
/// [`FormatError::Text`] (file `<text>`) with line and column for an unknown cell character or a ragged row;
/// [`FormatError::EmptyMap`] for text without cells.
pub fn parse_text_map(text: &str) -> Result<CategoricalMap, FormatError> {
    parse(text.strip_prefix('\u{feff}').unwrap_or(text), Path::new(INLINE))
}

/// The `.map` text of a map, top row first, each line ending in `\n`.
pub fn to_text_map(map: &CategoricalMap) -> String {
    let w = map.width() as usize;
    let mut text = String::with_capacity((w + 1) * map.height() as usize);
    for y in (0..map.height()).rev() {
        text.extend(map.row(y).iter().map(|s| s.to_char()));
        text.push('\n');
    }
    text
}

fn parse(text: &str, path: &Path) -> Result<CategoricalMap, FormatError> {
    let mut rows: Vec<Vec<State>> = Vec::new();
    let mut offset = 0;
    for (index, raw_line) in text.split_inclusive('\n').enumerate() {
        let line_start = offset;
        offset += raw_line.len();
        let line = raw_line.trim_end_matches('\n').trim_end_matches('\r');
        if line.starts_with(';') {
            continue;
        }
        let mut row = Vec::with_capacity(line.len());
        for (column, (byte, c)) in line.char_indices().enumerate() {
            match State::from_char(c) {
                Some(s) => row.push(s),
                None => {
                    let help = unknown_char_help(c);
                    return Err(text_error(
                        path,
                        text,
                        (index + 1, column + 1),
                        line_start + byte,
                        c.len_utf8(),
                        TextProblem::UnknownChar(c),
                        Some(help),
                    ));
                }
            }
        }
        if let Some(first) = rows.first() {
            if row.len() != first.len() && !is_trailing_blank(line, &text[offset..]) {
                return Err(text_error(
                    path,
                    text,
                    (index + 1, row.len().min(first.len()) + 1),
                    line_start,
                    line.len(),
                    TextProblem::RaggedRow { expected: first.len(), found: row.len() },
                    Some("every row of a map has the same number of cells".into()),
                ));
            }
        }
        if row.is_empty() && is_trailing_blank(line, &text[offset..]) {
            break;
        }
        rows.push(row);
    }
    let height = rows.len();
    let width = rows.first().map_or(0, Vec::len);
    if width == 0 || height == 0 {
        return Err(FormatError::EmptyMap { path: path.to_path_buf() });
    }
    let (Ok(w), Ok(h)) = (u32::try_from(width), u32::try_from(height)) else {
        return Err(FormatError::TooLarge { path: path.to_path_buf(), width: width as u64, height: height as u64 });
    };
    // Files are top row first, grids bottom row first.
    let cells: Vec<State> = rows.into_iter().rev().flatten().collect();
    Grid::from_cells(w, h, cells).ok_or(FormatError::EmptyMap { path: path.to_path_buf() })
}

/// An empty line after which only empty lines or comments follow ends the map.
fn is_trailing_blank(line: &str, rest: &str) -> bool {
    line.is_empty()
        && rest.lines().all(|l| {
            let l = l.trim_end_matches('\r');
            l.is_empty() || l.starts_with(';')
        })
}

fn unknown_char_help(c: char) -> String {
    let hint = if c.is_whitespace() { " (remove the blank)" } else { "" };
    format!("a row holds only `.` empty, `#` occupied, `?` unknown and `!` conflict{hint}")
}

fn text_error(
    path: &Path,
    text: &str,
    (line, column): (usize, usize),
    byte: usize,
    len: usize,
    problem: TextProblem,
    help: Option<String>,
) -> FormatError {
    // A span of at least one character, inside the text.
    let len = len.max(1).min(text.len().saturating_sub(byte));
    FormatError::Text(Box::new(TextError {
        path: path.to_path_buf(),
        line,
        column,
        problem,
        source_code: NamedSource::new(path.display().to_string(), text.to_string()),
        span: (byte, len).into(),
        help,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Cell;

    #[test]
    fn first_line_is_the_top_row() {
        let m = parse_text_map("#.\n?!\n").expect("valid");
        assert_eq!(*m.get(Cell::new(0, 1)), State::Occupied);
        assert_eq!(*m.get(Cell::new(1, 1)), State::Empty);
        assert_eq!(*m.get(Cell::new(0, 0)), State::Unknown);
        assert_eq!(*m.get(Cell::new(1, 0)), State::Conflict);
        assert_eq!(to_text_map(&m), "#.\n?!\n");
    }
}
