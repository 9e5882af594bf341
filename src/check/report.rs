//! Diagnostics as plain data, for `--format json`.

use miette::{Diagnostic, Severity};
use serde::Serialize;

/// One diagnostic, located by file, 1-based line and column (in characters).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Record {
    /// The file the diagnostic points into (absent with `line`).
    pub file: Option<String>,
    /// `"error"`, `"warning"` or `"advice"`.
    pub severity: &'static str,
    /// The error code, such as `gridlore::check::unknown_name`; empty if the diagnostic has none.
    pub code: String,
    /// The one-line message.
    pub message: String,
    /// Absent for problems without a place in the file (such as a bad `--set`).
    pub line: Option<usize>,
    /// 1-based, in characters; absent exactly when `line` is.
    pub column: Option<usize>,
    /// Where the first label ends (the position after its last character), 1-based.
    pub end_line: Option<usize>,
    /// 1-based, in characters; absent exactly when `end_line` is.
    pub end_column: Option<usize>,
    /// The other labels: a name's first declaration, the binding of a variable used outside it.
    pub related: Vec<Place>,
    /// The suggestion shown under the message, if any.
    pub help: Option<String>,
}

impl Record {
    /// The record of `d`, located by its first label in the program's files.
    pub fn new(d: &dyn Diagnostic, sources: &super::Sources) -> Record {
        let labels: Vec<miette::LabeledSpan> = d.labels().map(Iterator::collect).unwrap_or_default();
        let first = labels.first().and_then(|l| Place::of(l, sources));
        let related = labels.iter().skip(1).filter_map(|l| Place::of(l, sources)).collect();
        Record {
            file: first.as_ref().map(|p| p.file.clone()),
            line: first.as_ref().map(|p| p.line),
            column: first.as_ref().map(|p| p.column),
            end_line: first.as_ref().map(|p| p.end_line),
            end_column: first.as_ref().map(|p| p.end_column),
            related,
            severity: match d.severity() {
                Some(Severity::Warning) => "warning",
                Some(Severity::Advice) => "advice",
                Some(Severity::Error) | None => "error",
            },
            code: d.code().map(|c| c.to_string()).unwrap_or_default(),
            message: d.to_string(),
            help: d.help().map(|h| h.to_string()),
        }
    }
}

/// The JSON document of `gridlore check --format json`: stable field names, diagnostics in source order.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Report {
    /// The names of the root files, joined with ` + `.
    pub file: String,
    /// How many errors (0 when the program checked).
    pub errors: usize,
    /// How many warnings (0 when there are errors: they are not looked for then).
    pub warnings: usize,
    /// The errors, or else the warnings.
    pub diagnostics: Vec<Record>,
}

/// Reads and checks the program of `roots` (with `--set` `overrides`) and reports its diagnostics as data, with the
/// checked program when it has no error.
pub fn analyse(roots: &[super::Root], overrides: &[(String, String)]) -> (Report, Option<super::Checked>) {
    let file = roots.iter().map(|r| r.name.as_str()).collect::<Vec<_>>().join(" + ");
    let (sources, outcome) = super::analyse_roots(roots, overrides);
    match outcome {
        Ok(checked) => {
            let diagnostics: Vec<Record> = checked.warnings.iter().map(|w| Record::new(w, &sources)).collect();
            let report = Report { file, errors: 0, warnings: diagnostics.len(), diagnostics };
            (report, Some(checked))
        }
        Err(failure) => {
            let diagnostics: Vec<Record> =
                failure.diagnostics().into_iter().map(|d| Record::new(d, &sources)).collect();
            (Report { file, errors: diagnostics.len(), warnings: 0, diagnostics }, None)
        }
    }
}

/// A labelled stretch of a file: start and end, 1-based, end after the last character.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Place {
    /// The file.
    pub file: String,
    /// Start line.
    pub line: usize,
    /// Start column, in characters.
    pub column: usize,
    /// End line.
    pub end_line: usize,
    /// End column, in characters (exclusive).
    pub end_column: usize,
    /// The label's text, such as `first here`.
    pub label: Option<String>,
}

impl Place {
    fn of(l: &miette::LabeledSpan, sources: &super::Sources) -> Option<Place> {
        let (file, line, column) = sources.position(l.offset())?;
        let (_, end_line, end_column) = sources.position(l.offset() + l.len())?;
        Some(Place { file: file.to_string(), line, column, end_line, end_column, label: l.label().map(str::to_string) })
    }
}

/// The 1-based line and column of a byte offset (clamped to the text).
pub fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(source.len());
    while !source.is_char_boundary(end) {
        end -= 1;
    }
    let before = &source[..end];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns() {
        let text = "ab\ncdé\nf";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 3), (2, 1));
        assert_eq!(line_column(text, 7), (2, 4));
        assert_eq!(line_column(text, 8), (3, 1));
        assert_eq!(line_column(text, 99), (3, 2));
    }
}
