//! The solver (BK) as a benchmark method next to the baseline, through the
//! same `Method` interface the command line uses. The office program comes
//! from the hand-built IR of `tests/support` (independent of the rule loader),
//! configured as `gridlore bench basic` configures it.

use crate::support;

use gridlore::bench::basic::{self as bench, default_wall_len, structures, table};
use gridlore::bench::{Baseline, Method, Rules};
use gridlore::generate::uncertainty::{Params, LEVELS};
use gridlore::map::{CategoricalMap, State};
use support::office::{office_program, OfficeParams};

/// BK as `gridlore bench basic` configures it, on the hand-built office program.
fn bk() -> impl Method {
    let program = office_program(&OfficeParams { wall_len: default_wall_len(&truths()), ..OfficeParams::default() });
    Rules::new("BK", program)
}

fn truths() -> Vec<(String, CategoricalMap)> {
    structures().into_iter().map(|s| (s.name.to_owned(), s.truth)).collect()
}

/// Half the 15-cell width, rounded up: the window the paper's Table 2 run uses here.
#[test]
fn the_basic_bench_window_is_half_the_grid_width() {
    assert_eq!(default_wall_len(&truths()), 8);
}

#[test]
fn bk_runs_on_every_basic_structure_and_keeps_the_hard_constraints() {
    let bk = bk();
    let methods: [&dyn Method; 2] = [&Baseline, &bk];
    let cases = bench::cases(&truths(), &LEVELS, 1, &Params::with_fraction(0.0));
    let results = bench::run(cases, &methods, || {}).expect("both methods run");
    for r in &results {
        let d = &r.runs[1].derived;
        for ((&y, &d), c) in r.case.input.cells().iter().zip(d.cells()).zip(r.case.input.positions()) {
            assert!(y.is_uncertain() || d == y, "{}: fixed cell {c} changed", r.case.structure);
            assert!(d != State::Conflict || y == State::Conflict, "{}: new conflict at {c}", r.case.structure);
        }
    }
    let rows = bench::summarise(&results);
    assert_eq!(rows.len(), 8 * 3 * 2);
    // On these maps the rules derive more than they get wrong (paper: ACC > 85 %).
    for row in rows.iter().filter(|r| r.method == "BK") {
        assert!(row.metrics.acc.is_some_and(|a| a > 0.6), "{row:?}");
    }
}

/// The bar and the paper's finding (Table 2: BK about as accurate as
/// BL, mostly better): over the 10-seed benchmark, BK's mean ACC is at least
/// BL's, and BK sets fewer free cells occupied (TNR), the paper's 95–100 %.
#[test]
fn bk_is_at_least_as_accurate_as_the_baseline_on_average() {
    let bk = bk();
    let methods: [&dyn Method; 2] = [&Baseline, &bk];
    let cases = bench::cases(&truths(), &LEVELS, 10, &Params::with_fraction(0.0));
    let rows = bench::summarise(&bench::run(cases, &methods, || {}).expect("runs"));
    let means = bench::means(&rows);
    let all = |method: &str| &means.iter().find(|(l, r)| l.is_none() && r.method == method).expect("mean row").1;
    let defined = |v: Option<f64>| v.expect("defined over 240 maps");
    let (bl, bk) = (all("BL").metrics, all("BK").metrics);
    assert!(defined(bk.acc) >= defined(bl.acc), "BK ACC {:?} < BL ACC {:?}", bk.acc, bl.acc);
    assert!(defined(bk.tnr) >= defined(bl.tnr), "BK TNR {:?} < BL TNR {:?}", bk.tnr, bl.tnr);
}

/// Prints the full Table 2 with BL and BK (10 seeds):
/// `cargo test --release --test it bench::bk -- --ignored --nocapture`.
#[test]
#[ignore = "prints the 10-seed table; run on demand"]
fn print_table_two_with_bk() {
    let bk = bk();
    let methods: [&dyn Method; 2] = [&Baseline, &bk];
    let cases = bench::cases(&truths(), &LEVELS, 10, &Params::with_fraction(0.0));
    let results = bench::run(cases, &methods, || {}).expect("runs");
    let rows = bench::summarise(&results);
    println!(
        "{}\n{}\n{}",
        table::markdown(&rows),
        table::means_markdown(&bench::means(&rows)),
        table::legend(10, true, None)
    );
}
