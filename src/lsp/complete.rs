//! Completion: the names in scope at the cursor (variables of the rule around
//! it, parameters, stencils and rules of the whole program), the state words,
//! shapes, directions and built-in programs the checker knows, and the
//! keywords of the grammar.

use super::analysis::{contains, Analysis, DefKind};
use super::hover::shape_doc;
use crate::check::{BUILTIN, SHAPES, STATE_WORDS};
use crate::ir::Direction;
use lsp_types::{CompletionItem, CompletionItemKind, Documentation};
use std::collections::BTreeSet;

/// The grammar, whose keyword rules (`kw_NAME`, `NAME_kw`) and word-like
/// alternatives (`mass_kind`, `window_end_kind`) list the language's words.
const GRAMMAR: &str = include_str!("../../grammar/rules.pest");

/// Every word the grammar spells out as a keyword, sorted.
pub fn keywords() -> Vec<String> {
    let mut words = BTreeSet::new();
    for line in GRAMMAR.lines() {
        let Some((rule, body)) = line.split_once('=') else {
            continue;
        };
        let rule = rule.trim();
        let keyword_rule =
            rule.starts_with("kw_") || rule.ends_with("_kw") || rule == "mass_kind" || rule == "window_end_kind";
        if !keyword_rule {
            continue;
        }
        // The quoted literals of the rule's body: `"each"`, `"mass" | "belief"`.
        for (i, literal) in body.split('"').enumerate() {
            if i % 2 == 1 && !literal.is_empty() && literal.chars().all(|c| c.is_ascii_alphabetic()) {
                words.insert(literal.to_string());
            }
        }
    }
    words.into_iter().collect()
}

/// The completions at byte `offset` of the document.
pub fn complete(a: &Analysis, offset: usize) -> Vec<CompletionItem> {
    let text = a.sources.files().first().map_or("", |f| f.text.as_str());
    if in_comment(text, offset) {
        return Vec::new();
    }
    let mut seen = BTreeSet::new();
    let mut items = Vec::new();
    let mut add = |label: &str, kind: CompletionItemKind, detail: Option<String>, doc: Option<&str>| {
        if seen.insert(label.to_string()) {
            items.push(CompletionItem {
                label: label.to_string(),
                kind: Some(kind),
                detail,
                documentation: doc.map(|d| Documentation::String(d.to_string())),
                ..CompletionItem::default()
            });
        }
    };
    let document_end = text.len();
    for def in &a.index.defs {
        match def.kind {
            DefKind::Variable if def.name_span.end <= document_end && contains(def.span, offset) => {
                add(&def.name, CompletionItemKind::VARIABLE, Some("variable".into()), None)
            }
            DefKind::Param => {
                let detail = a
                    .checked
                    .as_ref()
                    .and_then(|c| c.program.param(&def.name))
                    .map(|p| format!("{} = {}", p.value.type_name(), p.value))
                    .unwrap_or_else(|| "parameter".into());
                add(&def.name, CompletionItemKind::CONSTANT, Some(detail), None)
            }
            DefKind::Stencil => add(&def.name, CompletionItemKind::STRUCT, Some("stencil".into()), None),
            DefKind::Rule => add(&def.name, CompletionItemKind::FUNCTION, Some("rule".into()), None),
            DefKind::Variable | DefKind::Group { .. } => {}
        }
    }
    for (word, set) in STATE_WORDS {
        add(word, CompletionItemKind::ENUM_MEMBER, Some(format!("state {set}")), None);
    }
    for shape in SHAPES {
        add(shape, CompletionItemKind::FUNCTION, Some("pattern or family".into()), Some(shape_doc(shape)));
    }
    for d in Direction::ALL {
        add(d.name(), CompletionItemKind::ENUM_MEMBER, Some("direction of `lines`".into()), None);
    }
    // The orientations `rects` and `placements` take.
    for word in ["rotations", "symmetries"] {
        add(word, CompletionItemKind::ENUM_MEMBER, Some("orientations".into()), None);
    }
    for (name, _) in BUILTIN {
        add(name, CompletionItemKind::MODULE, Some("built-in program (`include`)".into()), None);
    }
    for word in keywords() {
        add(&word, CompletionItemKind::KEYWORD, None, None);
    }
    items
}

/// Whether `offset` is after a `#` on its line (outside a quoted row or path).
fn in_comment(text: &str, offset: usize) -> bool {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let line_start = text[..end].rfind('\n').map_or(0, |i| i + 1);
    let mut quoted = false;
    for c in text[line_start..end].chars() {
        match c {
            '"' => quoted = !quoted,
            '#' if !quoted => return true,
            _ => {}
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keywords_come_from_the_grammar() {
        let words = keywords();
        for w in ["param", "rule", "weight", "hard", "include", "override", "revise", "each", "mass", "first", "size"] {
            assert!(words.iter().any(|k| k == w), "{w} missing from {words:?}");
        }
        assert!(!words.iter().any(|k| k == "ident_char" || k.is_empty()));
    }

    #[test]
    fn comments_have_no_completions() {
        assert!(in_comment("rule r # wei", 12));
        assert!(!in_comment("stencil s { \"#\" ", 15));
        assert!(!in_comment("rule r\n# x\nwei", 13));
    }
}
