//! Rule tests: expectations about a derived map, written in a `.map` file's
//! comment lines, so that a rule file can ship with maps that show what it does.
//!
//! ```text
//! ; expect (5,4) empty
//! ; expect region (3,3)-(6,5) {empty, unknown}
//! ```
//!
//! Cells are in the paper's coordinates (x rightward, y upward, (0,0) the
//! bottom-left cell); a state is a word or a set as in the rule language
//! (`empty`, `occupied`, `unknown`, `conflict`, `uncertain`, `fixed`, `any`,
//! `{empty, unknown}`). A region is the rectangle between two corner cells.

use crate::map::{CategoricalMap, Cell, State, StateSet};

/// One expectation, with the line it was written on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Expectation {
    /// 1-based line of the map file.
    pub line: usize,
    /// The expectation as written, after `expect`.
    pub text: String,
    /// The cells it is about: one, or a rectangle's.
    pub from: Cell,
    /// The opposite corner (equal to `from` for one cell).
    pub to: Cell,
    /// The states the derived map may have there.
    pub states: StateSet,
}

/// A line that starts with `; expect` but says nothing this module understands.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("line {line}, column {column}: {message}")]
pub struct BadExpectation {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters) where the problem starts.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

/// Every `; expect ...` line of a `.map` file's text, in order.
///
/// # Errors
/// The first line that starts with `; expect` and cannot be read.
pub fn parse(text: &str) -> Result<Vec<Expectation>, BadExpectation> {
    let mut out = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let Some(rest) = raw.strip_prefix(';') else { continue };
        let trimmed = rest.trim_start();
        let Some(body) = trimmed.strip_prefix("expect") else { continue };
        if !body.starts_with(char::is_whitespace) {
            continue;
        }
        let column = raw.len() - body.len() + 1;
        out.push(expectation(i + 1, column, body.trim()).map_err(|(offset, message)| BadExpectation {
            line: i + 1,
            column: column + offset + (body.len() - body.trim_start().len()),
            message,
        })?);
    }
    Ok(out)
}

/// `(x,y) STATES` or `region (x1,y1)-(x2,y2) STATES`; errors carry their offset in `body`.
fn expectation(line: usize, _column: usize, body: &str) -> Result<Expectation, (usize, String)> {
    let (region, rest) = match body.strip_prefix("region") {
        Some(r) => (true, r.trim_start()),
        None => (false, body),
    };
    let start = body.len() - rest.len();
    let (from, after) = cell(rest).map_err(|m| (start, m))?;
    let (to, after) = if region {
        let after = after.trim_start();
        let Some(second) = after.strip_prefix('-') else {
            return Err((body.len() - after.len(), "expected `-` and the region's other corner, `(x2,y2)`".into()));
        };
        let second = second.trim_start();
        cell(second).map_err(|m| (body.len() - second.len(), m))?
    } else {
        (from, after)
    };
    let words = after.trim();
    let states = states(words).map_err(|m| (body.len() - after.trim_start().len(), m))?;
    Ok(Expectation { line, text: body.to_string(), from, to, states })
}

/// `(x,y)` at the start of `s`, and what follows.
fn cell(s: &str) -> Result<(Cell, &str), String> {
    let inner = s.strip_prefix('(').ok_or("expected a cell `(x,y)`")?;
    let close = inner.find(')').ok_or("expected `)` after the cell's coordinates")?;
    let (x, y) = inner[..close].split_once(',').ok_or("expected `(x,y)`: two numbers and a comma")?;
    let number = |t: &str| t.trim().parse::<u32>().map_err(|_| format!("`{}` is not a cell coordinate", t.trim()));
    Ok((Cell::new(number(x)?, number(y)?), &inner[close + 1..]))
}

/// A state word or `{w, w, ...}`.
fn states(s: &str) -> Result<StateSet, String> {
    let words: Vec<&str> = match s.strip_prefix('{').and_then(|r| r.strip_suffix('}')) {
        Some(inner) => inner.split(',').map(str::trim).collect(),
        None => vec![s],
    };
    let mut set = StateSet::EMPTY;
    for w in words {
        let one = match w {
            "uncertain" => StateSet::UNCERTAIN,
            "fixed" => StateSet::FIXED,
            "any" => StateSet::ALL,
            w => StateSet::single(State::from_name(w).ok_or_else(|| {
                format!(
                    "`{w}` is not a state: write empty, occupied, unknown, conflict, uncertain, fixed, any or {{...}}"
                )
            })?),
        };
        set = set.union(one);
    }
    Ok(set)
}

/// What the derived map has where an expectation looked: `None` when it holds.
pub fn failure(e: &Expectation, derived: &CategoricalMap) -> Option<String> {
    let (x0, x1) = (e.from.x.min(e.to.x), e.from.x.max(e.to.x));
    let (y0, y1) = (e.from.y.min(e.to.y), e.from.y.max(e.to.y));
    if x1 >= derived.width() || y1 >= derived.height() {
        return Some(format!("outside the {} × {} map", derived.width(), derived.height()));
    }
    let wrong: Vec<(Cell, State)> = (y0..=y1)
        .flat_map(|y| (x0..=x1).map(move |x| Cell::new(x, y)))
        .map(|c| (c, *derived.get(c)))
        .filter(|(_, s)| !e.states.contains(*s))
        .collect();
    match wrong.as_slice() {
        [] => None,
        [(_, s)] if x0 == x1 && y0 == y1 => Some(format!("derived {}", s.name())),
        [(c, s), ..] => Some(format!(
            "{} of {} cells differ, first {c} derived {}",
            wrong.len(),
            (x1 - x0 + 1) * (y1 - y0 + 1),
            s.name()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expectations_are_read_with_their_lines() {
        let text = "; a comment\n; expect (5,4) empty\n...\n;expect region (3,3)-(6, 5) {empty, unknown}\n";
        let e = parse(text).expect("parses");
        assert_eq!(e.len(), 2);
        assert_eq!(
            (e[0].line, e[0].from, e[0].to, e[0].states),
            (2, Cell::new(5, 4), Cell::new(5, 4), StateSet::single(State::Empty))
        );
        assert_eq!((e[1].line, e[1].from, e[1].to), (4, Cell::new(3, 3), Cell::new(6, 5)));
        assert_eq!(e[1].states, StateSet::single(State::Empty).union(StateSet::single(State::Unknown)));
        // `expected` is not `expect`.
        assert!(parse("; expected nothing\n").expect("parses").is_empty());
    }

    #[test]
    fn a_bad_expectation_names_its_line_and_column() {
        let err = parse("...\n; expect (5,4) emty\n").expect_err("bad state");
        assert_eq!((err.line, err.column), (2, 16));
        assert!(err.message.contains("`emty` is not a state"), "{}", err.message);
        let err = parse("; expect region (1,1) empty\n").expect_err("no corner");
        assert_eq!((err.line, err.column), (1, 23));
        let err = parse("; expect (x,1) empty\n").expect_err("not a number");
        assert_eq!(err.line, 1);
    }

    #[test]
    fn failures_say_what_was_derived() {
        let map = crate::map::Grid::filled(3, 2, State::Empty);
        let e = parse("; expect (1,1) occupied\n; expect region (0,0)-(2,1) fixed\n; expect (3,0) empty\n")
            .expect("parses");
        assert_eq!(failure(&e[0], &map).as_deref(), Some("derived empty"));
        assert_eq!(failure(&e[1], &map), None);
        assert_eq!(failure(&e[2], &map).as_deref(), Some("outside the 3 × 2 map"));
    }
}
