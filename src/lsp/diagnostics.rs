//! The checker's diagnostics as the protocol's: the records of `gridlore check
//! --format json` (same codes, messages, help and places), their 1-based
//! character columns turned into positions of the negotiated encoding.

use super::analysis::Analysis;
use super::navigate;
use super::position::{path_to_uri, Encoding, LineIndex};
use crate::check::report::{Place, Record};
use crate::check::{SourceFile, Sources};
use lsp_types::{Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Range, Uri};

/// The diagnostics of the document `uri`, whose program `a` is. A problem in
/// an included file is put on the `include` of the document that led to it,
/// with its place in that file as related information.
pub fn diagnostics(a: &Analysis, uri: &Uri, encoding: Encoding) -> Vec<Diagnostic> {
    a.records.iter().map(|r| diagnostic(a, uri, encoding, r)).collect()
}

fn diagnostic(a: &Analysis, uri: &Uri, encoding: Encoding, r: &Record) -> Diagnostic {
    let files = a.sources.files();
    let file = r.file.as_deref().and_then(|name| files.iter().position(|f| f.name == name));
    let mut related = Vec::new();
    let range = match (file, r.line, r.column, r.end_line, r.end_column) {
        (Some(0), Some(line), Some(column), Some(end_line), Some(end_column)) => {
            range_of(&files[0], encoding, (line, column), (end_line, end_column))
        }
        (Some(i), Some(line), Some(column), Some(end_line), Some(end_column)) => {
            if let Some(location) = file_location(&a.sources, i, encoding, (line, column), (end_line, end_column)) {
                related.push(DiagnosticRelatedInformation { location, message: r.message.clone() });
            }
            including(a, uri, encoding, i)
        }
        // Not located in a file (as a bad `--set` is not): the document's start.
        _ => Range::default(),
    };
    for place in &r.related {
        if let Some(location) = place_location(a, uri, encoding, place) {
            let message = place.label.clone().unwrap_or_else(|| "related".into());
            related.push(DiagnosticRelatedInformation { location, message });
        }
    }
    if let Some(help) = &r.help {
        related.push(DiagnosticRelatedInformation {
            location: Location { uri: uri.clone(), range },
            message: format!("help: {help}"),
        });
    }
    Diagnostic {
        range,
        severity: Some(match r.severity {
            "warning" => DiagnosticSeverity::WARNING,
            "advice" => DiagnosticSeverity::INFORMATION,
            _ => DiagnosticSeverity::ERROR,
        }),
        code: (!r.code.is_empty()).then(|| NumberOrString::String(r.code.clone())),
        source: Some("gridlore".into()),
        message: r.message.clone(),
        related_information: (!related.is_empty()).then_some(related),
        ..Diagnostic::default()
    }
}

/// The range between two 1-based (line, character column) places of a file.
fn range_of(file: &SourceFile, encoding: Encoding, start: (usize, usize), end: (usize, usize)) -> Range {
    let lines = LineIndex::new(&file.text, encoding);
    let from = lines.offset_of_line_column(start.0, start.1);
    let to = lines.offset_of_line_column(end.0, end.1);
    lines.range(from, to)
}

/// A place in the program's file `index` (not the document), if that file is on disk.
fn file_location(
    sources: &Sources,
    index: usize,
    encoding: Encoding,
    start: (usize, usize),
    end: (usize, usize),
) -> Option<Location> {
    let file = sources.files().get(index)?;
    Some(Location { uri: path_to_uri(file.path.as_deref()?)?, range: range_of(file, encoding, start, end) })
}

fn place_location(a: &Analysis, uri: &Uri, encoding: Encoding, p: &Place) -> Option<Location> {
    let index = a.sources.files().iter().position(|f| f.name == p.file)?;
    if index == 0 {
        let range = range_of(&a.sources.files()[0], encoding, (p.line, p.column), (p.end_line, p.end_column));
        return Some(Location { uri: uri.clone(), range });
    }
    file_location(&a.sources, index, encoding, (p.line, p.column), (p.end_line, p.end_column))
}

/// The `include` of the document that read the program's file `index`: files
/// are read depth first, so it is the last `include` of the document that
/// read a file at or before `index`.
fn including(a: &Analysis, uri: &Uri, encoding: Encoding, index: usize) -> Range {
    let Some(document) = a.sources.files().first() else {
        return Range::default();
    };
    let end = document.text.len();
    let site = a
        .index
        .includes
        .iter()
        .filter(|s| s.whole.end <= end && s.file.is_some_and(|f| f <= index))
        .max_by_key(|s| s.file);
    match site.and_then(|s| navigate::location(&a.sources, uri, encoding, s.whole)) {
        Some(location) => location.range,
        None => Range::default(),
    }
}
