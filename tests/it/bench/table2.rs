//! The benchmark runner, its averaging and the Markdown table.

use gridlore::bench::basic::{self as bench, table};
use gridlore::bench::{At, Baseline, FnMethod, Method, MethodError, RunError};
use gridlore::format::parse_text_map as parse;
use gridlore::generate::uncertainty::Params;
use gridlore::map::CategoricalMap;

fn room() -> Vec<(String, CategoricalMap)> {
    let truth = parse("######\n#....#\n#....#\n#....#\n######\n").expect("map");
    vec![("room".to_owned(), truth)]
}

#[test]
fn oracle_and_identity_bracket_the_criteria() {
    let truths = room();
    let truth = truths[0].1.clone();
    let oracle = FnMethod::new("ORACLE", move |_: &CategoricalMap| -> Result<_, MethodError> { Ok(truth.clone()) });
    let identity = FnMethod::new("ID", |y: &CategoricalMap| -> Result<_, MethodError> { Ok(y.clone()) });
    let methods: [&dyn Method; 3] = [&oracle, &identity, &Baseline];
    let cases = bench::cases(&truths, &[0.1, 0.3], 4, &Params::with_fraction(0.0));
    assert_eq!(cases.len(), 8);
    let results = bench::run(cases, &methods, || {}).expect("runs");
    let rows = bench::summarise(&results);
    assert_eq!(rows.len(), 2 * 3, "one row per level and method");
    for r in &rows {
        assert_eq!(r.repetitions, 4);
        let uncertain = r.input.unknown + r.input.conflict;
        assert!((uncertain - r.level).abs() < 0.02, "{uncertain} vs {}", r.level);
        match r.method.as_str() {
            "ORACLE" => {
                assert_eq!(r.metrics.cor_d, Some(1.0));
                assert_eq!(r.metrics.acc, Some(1.0));
            }
            "ID" => {
                assert_eq!(r.metrics.not_d, Some(1.0));
                assert_eq!(r.metrics.acc, None, "never derived: ACC undefined");
            }
            _ => assert!(r.metrics.acc.is_some_and(|a| a > 0.5), "{r:?}"),
        }
    }
    let md = table::markdown(&rows);
    let id_row = md.lines().find(|l| l.contains("| ID |")).expect("ID row");
    assert!(id_row.contains("| – |"), "{id_row}");
    assert!(md.lines().nth(2).is_some_and(|l| l.starts_with("| room 10% |")));
    assert_eq!(md.lines().filter(|l| l.starts_with("| room")).count(), 2);
}

#[test]
fn a_failing_method_names_the_case() {
    let failing = FnMethod::new("BAD", |_: &CategoricalMap| -> Result<CategoricalMap, MethodError> {
        Err("solver gave up".into())
    });
    let cases = bench::cases(&room(), &[0.2], 1, &Params::with_fraction(0.0));
    let err = bench::run(cases, &[&failing], || {}).expect_err("fails");
    assert!(matches!(&err, RunError::Method { at: At::Case { repetition: 0, .. }, .. }));
    assert_eq!(err.to_string(), "method `BAD` failed on `room` at 20 % uncertainty, repetition 0");
}

#[test]
fn a_method_returning_the_wrong_shape_is_an_error() {
    let shrink = FnMethod::new("SHRINK", |_: &CategoricalMap| -> Result<_, MethodError> {
        Ok(CategoricalMap::filled(1, 1, gridlore::map::State::Empty))
    });
    let cases = bench::cases(&room(), &[0.2], 1, &Params::with_fraction(0.0));
    let err = bench::run(cases, &[&shrink], || {}).expect_err("fails");
    assert!(matches!(err, RunError::Shape { .. }), "{err}");
}

#[test]
fn cases_are_reproducible_and_keep_earlier_repetitions() {
    let a = bench::cases(&room(), &[0.2], 2, &Params::with_fraction(0.0));
    let b = bench::cases(&room(), &[0.2], 3, &Params::with_fraction(0.0));
    assert_eq!(a[0].input, b[0].input);
    assert_eq!(a[1].input, b[1].input);
    assert_ne!(a[0].seed, a[1].seed);
}

/// Per-level and overall means count each (structure, level) row once and
/// skip criteria a row leaves undefined.
#[test]
fn means_count_each_structure_once_and_skip_undefined_ratios() {
    let oracle_rows = |structure: &str| {
        let truths = vec![(structure.to_owned(), room()[0].1.clone())];
        let truth = truths[0].1.clone();
        let oracle = FnMethod::new("ORACLE", move |_: &CategoricalMap| -> Result<_, MethodError> { Ok(truth.clone()) });
        let identity = FnMethod::new("ID", |y: &CategoricalMap| -> Result<_, MethodError> { Ok(y.clone()) });
        let methods: [&dyn Method; 2] = [&oracle, &identity];
        let cases = bench::cases(&truths, &[0.1, 0.2], 2, &Params::with_fraction(0.0));
        bench::summarise(&bench::run(cases, &methods, || {}).expect("runs"))
    };
    let mut rows = oracle_rows("a");
    rows.extend(oracle_rows("b"));
    // Make one structure's ORACLE rows differ so the mean is visible: ACC 0.5 at 10 %.
    for r in rows.iter_mut().filter(|r| r.structure == "b" && r.method == "ORACLE" && r.level == 0.1) {
        r.metrics.acc = Some(0.5);
    }
    let means = bench::means(&rows);
    let levels: Vec<(Option<f64>, &str)> = means.iter().map(|(l, r)| (*l, r.method.as_str())).collect();
    assert_eq!(
        levels,
        [
            (Some(0.1), "ORACLE"),
            (Some(0.1), "ID"),
            (Some(0.2), "ORACLE"),
            (Some(0.2), "ID"),
            (None, "ORACLE"),
            (None, "ID")
        ]
    );
    let acc = |level: Option<f64>, method: &str| {
        means.iter().find(|(l, r)| *l == level && r.method == method).and_then(|(_, r)| r.metrics.acc)
    };
    assert_eq!(acc(Some(0.1), "ORACLE"), Some(0.75));
    assert_eq!(acc(Some(0.2), "ORACLE"), Some(1.0));
    assert_eq!(acc(None, "ORACLE"), Some(0.875), "four rows, each once");
    assert_eq!(acc(None, "ID"), None, "identity derives nothing: ACC undefined everywhere");
    let all_id = &means.iter().find(|(l, r)| l.is_none() && r.method == "ID").expect("row").1;
    assert_eq!(all_id.metrics.not_d, Some(1.0));
    assert_eq!(all_id.repetitions, 8);
    let md = table::means_markdown(&means);
    assert!(md.contains("| all |") && md.contains("| 87.5% |") && md.contains("| – |"), "{md}");
}
