//! Go to definition, find references and the document's outline.

use super::analysis::{Analysis, DefKind};
use super::position::{path_to_uri, Encoding, LineIndex};
use crate::ast::{IncludeTarget, Item};
use crate::check::Sources;
use crate::diag::Span;
use lsp_types::{DocumentSymbol, Location, Position, Range, SymbolKind, Uri};

/// Where a span of the program is: the document itself (the program's first
/// file) or a file on disk; `None` inside a built-in program.
pub fn location(sources: &Sources, document: &Uri, encoding: Encoding, span: Span) -> Option<Location> {
    let index = sources.files().iter().rposition(|f| f.base <= span.start && span.start <= f.base + f.text.len())?;
    let file = &sources.files()[index];
    let uri = if index == 0 { document.clone() } else { path_to_uri(file.path.as_deref()?)? };
    let lines = LineIndex::new(&file.text, encoding);
    Some(Location { uri, range: lines.range(span.start - file.base, span.end.saturating_sub(file.base)) })
}

/// The start of a file on disk, for an `include` of it.
fn file_start(path: &std::path::Path) -> Option<Location> {
    if !path.is_file() {
        return None;
    }
    let start = Position::new(0, 0);
    Some(Location { uri: path_to_uri(path)?, range: Range::new(start, start) })
}

/// The declaration of the name at `offset`, or the file an `include` there names.
pub fn definition(a: &Analysis, document: &Uri, encoding: Encoding, offset: usize) -> Option<Location> {
    if let Some(o) = a.occurrence_at(offset) {
        let def = a.index.defs.get(o.def)?;
        return location(&a.sources, document, encoding, def.name_span);
    }
    let site = a.include_at(offset)?;
    file_start(site.path.as_deref()?)
}

/// Every place the name at `offset` is written (its declaration when
/// `declaration`), or every `include` of the file an `include` there names.
pub fn references(a: &Analysis, document: &Uri, encoding: Encoding, offset: usize, declaration: bool) -> Vec<Location> {
    let spans: Vec<Span> = if let Some(o) = a.occurrence_at(offset) {
        let def = o.def;
        a.index.occurrences.iter().filter(|r| r.def == def && (declaration || !r.decl)).map(|r| r.span).collect()
    } else if let Some(site) = a.include_at(offset) {
        let same = |other: &super::analysis::IncludeSite| match (&site.path, &other.path) {
            (Some(p), Some(q)) => canonical(p) == canonical(q),
            (None, None) => site.written == other.written,
            _ => false,
        };
        a.index.includes.iter().filter(|i| same(i)).map(|i| i.span).collect()
    } else {
        Vec::new()
    };
    let mut found: Vec<Location> =
        spans.into_iter().filter_map(|s| location(&a.sources, document, encoding, s)).collect();
    found.dedup_by(|x, y| x.uri == y.uri && x.range == y.range);
    found
}

fn canonical(p: &std::path::Path) -> std::path::PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

/// The document's declarations, in order: parameters, stencils (their groups
/// inside), rules, `revise`, `override` and `include`.
#[allow(deprecated)] // `DocumentSymbol::deprecated` has no replacement field to leave out.
pub fn symbols(a: &Analysis, encoding: Encoding) -> Vec<DocumentSymbol> {
    let Some(file) = a.sources.files().first() else {
        return Vec::new();
    };
    let lines = LineIndex::new(&file.text, encoding);
    let symbol = |name: String, detail: Option<String>, kind, whole: Span, name_span: Span, children| DocumentSymbol {
        name,
        detail,
        kind,
        tags: None,
        deprecated: None,
        range: lines.range(whole.start, whole.end),
        selection_range: lines.range(name_span.start, name_span.end),
        children,
    };
    let text = |s: Span| file.text.get(s.start..s.end).unwrap_or("").to_string();
    let mut out = Vec::new();
    for item in &a.items {
        out.push(match item {
            Item::Param(p) => {
                let detail = format!("{} = {}", p.ty.node, p.value.node);
                symbol(p.name.node.clone(), Some(detail), SymbolKind::CONSTANT, p.span, p.name.span, None)
            }
            Item::Stencil(s) => {
                let groups = a
                    .index
                    .defs
                    .iter()
                    .filter(|d| matches!(d.kind, DefKind::Group { .. }) && d.span == s.span)
                    .map(|g| symbol(g.name.clone(), None, SymbolKind::ENUM_MEMBER, g.name_span, g.name_span, None))
                    .collect();
                let size = format!("{}×{}", s.rows.first().map_or(0, |r| r.node.chars().count()), s.rows.len());
                symbol(s.name.node.clone(), Some(size), SymbolKind::STRUCT, s.span, s.name.span, Some(groups))
            }
            Item::Rule(r) => {
                let detail = text(r.weight.span);
                symbol(r.name.node.clone(), Some(detail), SymbolKind::FUNCTION, r.span, r.name.span, None)
            }
            Item::Revise(r) => {
                let detail = text(r.weight.span);
                symbol(
                    format!("revise {}", text(r.name.span)),
                    Some(detail),
                    SymbolKind::FUNCTION,
                    r.span,
                    r.name.span,
                    None,
                )
            }
            Item::Override(o) => {
                let detail = format!("= {}", o.value.node);
                symbol(
                    format!("override {}", o.name.node),
                    Some(detail),
                    SymbolKind::PROPERTY,
                    o.span,
                    o.name.span,
                    None,
                )
            }
            Item::Include(i) => {
                let (name, span) = match &i.target {
                    IncludeTarget::Builtin(n) => (n.node.clone(), n.span),
                    IncludeTarget::Path(p) => (format!("\"{}\"", p.node), p.span),
                };
                symbol(format!("include {name}"), None, SymbolKind::FILE, i.span, span, None)
            }
        });
    }
    out
}
