//! `gridlore show` prints source: every fixture that checks, every shipped
//! program and every program the fuzz tests of `never_panics` get checked print to text that checks back to the
//! same IR (spans aside, since the text differs), and printing is a fixpoint.

use super::fixtures::overrides;
use gridlore::check::{self, Root};
use gridlore::ir::Program;

/// The IR's Debug text with every `Span { start: .., end: .. }` blanked: the
/// printed program puts each node somewhere else in its text.
pub(super) fn without_spans(p: &Program) -> String {
    blank_spans(&format!("{p:?}"))
}

/// A `Debug` text with every `Span { start: .., end: .. }` written as `Span`.
pub(super) fn blank_spans(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("Span { start: ") {
        out.push_str(&rest[..at]);
        let tail = &rest[at..];
        let end = tail.find('}').expect("a span closes") + 1;
        out.push_str("Span");
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// Prints `p`, checks the text, and requires the same IR and the same text again.
pub(super) fn round_trips(name: &str, p: &Program) {
    let printed = p.to_string();
    let again = match check::load(name, &printed, &[]) {
        Ok(c) => c.program,
        Err(e) => panic!("{name}: the printed program does not check: {e:?}\n{printed}"),
    };
    // Parameters set on the command line print with a comment only; the flag itself is not source.
    let mut expected = p.clone();
    for param in &mut expected.params {
        param.overridden = false;
    }
    assert_eq!(without_spans(&again), without_spans(&expected), "{name}: the IR changed\n{printed}");
    assert_eq!(again.to_string(), expected.to_string(), "{name}: printing is no fixpoint");
}

#[test]
fn every_fixture_and_shipped_program_prints_back_to_the_same_ir() {
    let mut checked = 0;
    let folders = ["tests/lang/ok", "rules"];
    for folder in folders {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(folder);
        let mut paths: Vec<_> = std::fs::read_dir(&dir).expect("folder").flatten().map(|e| e.path()).collect();
        paths.sort();
        for path in paths.into_iter().filter(|p| p.extension().is_some_and(|e| e == "rules")) {
            let text = std::fs::read_to_string(&path).expect("read");
            let root = Root { path: Some(path.clone()), ..Root::text(path.display().to_string(), text.clone()) };
            let p = check::load_roots(&[root], &overrides(&text)).expect("checks").program;
            round_trips(&path.display().to_string(), &p);
            checked += 1;
        }
    }
    assert!(checked >= 20, "only {checked} programs");
}

#[test]
fn the_built_in_programs_print_back_to_the_same_ir() {
    let p = check::load("office", gridlore::OFFICE_RULES, &[("wall_len".into(), "9".into())]).expect("checks");
    round_trips("office", &p.program);
}
