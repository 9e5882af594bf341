//! The parser, checker and formatter never panic: on arbitrary text, on soups of the
//! language's own tokens, and on the shipped program with random edits.
//! Every diagnostic is also rendered, which fails on spans outside the text.

use gridlore::check;
use miette::{Diagnostic, GraphicalReportHandler, GraphicalTheme, NamedSource, Report};
use proptest::prelude::*;

const VOCABULARY: &[&str] = &[
    "param",
    "stencil",
    "rule",
    "weight",
    "hard",
    "at",
    "for",
    "some",
    "in",
    "when",
    "then",
    "or",
    "and",
    "not",
    "true",
    "false",
    "is",
    "fused",
    "cell",
    "count",
    "all",
    "any",
    "here",
    "except",
    "on",
    "int",
    "ratio",
    "empty",
    "occupied",
    "unknown",
    "conflict",
    "uncertain",
    "fixed",
    "moore",
    "vonneumann",
    "rect",
    "rects",
    "lines",
    "placements",
    "horizontal",
    "vertical",
    "diagonal",
    "antidiagonal",
    "n",
    "w",
    "p",
    "p.L",
    "L",
    "x",
    ":",
    ",",
    "=",
    ".",
    "{",
    "}",
    "(",
    ")",
    ">=",
    ">",
    "<=",
    "<",
    "==",
    "!=",
    "0",
    "1",
    "5",
    "51",
    "70%",
    "150%",
    "3/8",
    "3/0",
    "0.7",
    "-2",
    "\"L..L\"",
    "\".ff.\"",
    "\"",
    "#",
    "\n",
    "99999999999999999999",
    "é",
    "%",
    // Every construct of the language besides the words above: regions and their borders, masses, modules,
    // revisions, priorities, arithmetic.
    "regions",
    "border",
    "size",
    "max",
    "mass",
    "belief",
    "plausibility",
    "include",
    "office",
    "\"other.rules\"",
    "override",
    "revise",
    "each",
    "around",
    "first",
    "last",
    "row",
    "r",
    "@",
    "*",
    "+",
    "-",
    "/",
    "..",
    "[",
    "]",
];

fn exercise(source: &str, overrides: &[(String, String)]) {
    // The formatter refuses what does not parse and is a fixpoint on what does.
    if let Ok(formatted) = gridlore::fmt::format_source(source) {
        assert_eq!(gridlore::fmt::format_source(&formatted).as_ref(), Ok(&formatted), "{source:?}");
    }
    match check::analyse(source, overrides) {
        Ok(checked) => {
            // The printer must cope with whatever the checker accepted, and print it back.
            super::show_round_trip::round_trips("fuzz", &checked.program);
            for w in checked.warnings {
                render(Report::new(w).with_source_code(NamedSource::new("fuzz", source.to_string())));
            }
        }
        Err(failure) => {
            for d in failure.diagnostics() {
                for label in d.labels().into_iter().flatten() {
                    assert!(label.offset() + label.len() <= source.len(), "label outside the text");
                }
            }
            if let Err(report) = check::load("fuzz", source, overrides) {
                render(Report::new(report));
            }
        }
    }
}

fn render(report: Report) {
    let mut out = String::new();
    let d: &dyn Diagnostic = report.as_ref();
    GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor())
        .with_width(80)
        .render_report(&mut out, d)
        .expect("render");
    assert!(!out.is_empty());
}

fn token_soup() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(VOCABULARY), 0..60).prop_map(|tokens| tokens.join(" "))
}

/// The office program with a few characters deleted, replaced or inserted.
fn mutated_office() -> impl Strategy<Value = String> {
    let len = gridlore::OFFICE_RULES.len();
    prop::collection::vec((0..len, prop::sample::select(VOCABULARY), 0..3u8), 1..4).prop_map(|edits| {
        let mut text = gridlore::OFFICE_RULES.to_string();
        for (at, token, kind) in edits {
            let mut at = at.min(text.len());
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            let end = (at + 3).min(text.len());
            let end = (end..=text.len()).find(|&e| text.is_char_boundary(e)).unwrap_or(text.len());
            match kind {
                0 => text.replace_range(at..end, ""),
                1 => text.replace_range(at..end, token),
                _ => text.insert_str(at, token),
            }
        }
        text
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_text(source in "\\PC{0,200}") {
        exercise(&source, &[]);
    }

    #[test]
    fn token_soups(source in token_soup()) {
        exercise(&source, &[]);
    }

    /// Soups inside a rule skeleton reach the checker more often.
    #[test]
    fn rule_bodies(guard in token_soup(), body in token_soup()) {
        exercise(&format!("param k: int = 2\nstencil s {{ \"L.L\" }}\nrule r weight 1 {{\n  for some p in placements(s on L)\n  when {guard}\n  then {body}\n}}"), &[]);
        exercise(&format!("rule r weight 1 {{ then count(n in {guard}: {body}) >= 1 }}"), &[]);
    }

    #[test]
    fn edited_office_rules(source in mutated_office(), value in "\\PC{0,8}") {
        exercise(&source, &[("wall_len".to_string(), value)]);
    }
}
