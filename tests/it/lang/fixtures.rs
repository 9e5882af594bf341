//! Fixture-driven tests of the rule language front end: every file under
//! `tests/lang/ok/` checks and its IR is snapshotted; every file under
//! `tests/lang/err/` fails and its rendered diagnostics are snapshotted.
//! A fixture's `# set: NAME=VALUE` lines are passed as `--set` overrides.

use gridlore::check::{self, Failure};
use miette::{Diagnostic, GraphicalReportHandler, GraphicalTheme, NamedSource, Report};

pub(super) fn overrides(source: &str) -> Vec<(String, String)> {
    source
        .lines()
        .filter_map(|l| l.strip_prefix("# set: "))
        .filter_map(|kv| kv.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// Renders a diagnostic without colour at a fixed width, as a user sees it.
fn render(d: &dyn Diagnostic) -> String {
    let mut out = String::new();
    GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor())
        .with_width(100)
        .render_report(&mut out, d)
        .expect("rendering into a string");
    out
}

fn render_with_source(name: &str, source: &str, d: impl Diagnostic + Send + Sync + 'static) -> String {
    let report = Report::new(d).with_source_code(NamedSource::new(name, source.to_string()));
    render(report.as_ref())
}

#[test]
fn ok_fixtures() {
    insta::glob!("../../lang", "ok/*.rules", |path| {
        let source = std::fs::read_to_string(path).expect("fixture");
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("fixture");
        let checked = match check::analyse(&source, &overrides(&source)) {
            Ok(c) => c,
            Err(failure) => {
                let rendered: Vec<String> = failure.diagnostics().into_iter().map(render).collect();
                panic!("{name} should check:\n{}", rendered.join("\n"));
            }
        };
        let mut out = checked.program.to_string();
        for w in checked.warnings {
            out.push('\n');
            out.push_str(&render_with_source(name, &source, w));
        }
        insta::assert_snapshot!(out);
    });
}

#[test]
fn err_fixtures() {
    insta::glob!("../../lang", "err/*.rules", |path| {
        let source = std::fs::read_to_string(path).expect("fixture");
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("fixture");
        let report = match check::load(name, &source, &overrides(&source)) {
            Ok(_) => panic!("{name} should not check"),
            Err(report) => report,
        };
        insta::assert_snapshot!(render(&report));
    });
}

/// Errors come out sorted by position, all of them, not only the first.
#[test]
fn errors_are_collected_and_sorted() {
    let source = "rule a weight 0 { then cell(here) is ocupied }\nrule b weight 1 { then cell(here) is emty }\n";
    let Err(Failure::Check(errors)) = check::analyse(source, &[]) else {
        panic!("expected check errors");
    };
    let codes: Vec<String> = errors.iter().map(|e| e.code().map(|c| c.to_string()).unwrap_or_default()).collect();
    assert_eq!(
        codes,
        ["gridlore::check::weight_not_positive", "gridlore::check::unknown_state", "gridlore::check::unknown_state"]
    );
    let offsets: Vec<usize> = errors.iter().map(|e| e.offset()).collect();
    assert!(offsets.windows(2).all(|w| w[0] <= w[1]));
}
