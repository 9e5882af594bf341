//! The pieces every benchmark shares: sizes, medians, ground-truth folders,
//! refusing to overwrite inputs, the scaling table's rows and the I/O report.

use gridlore::bench::basic::{read_truths, TruthsError};
use gridlore::bench::markdown::median;
use gridlore::bench::real::{office_configs, Bench};
use gridlore::bench::solve::{parse_size, row, External, Measured, SolveBenchError, SolveCase};
use gridlore::format::parse_text_map as parse;
use gridlore::map::CategoricalMap;
use std::time::Duration;

#[test]
fn sizes_are_n_or_w_by_h() {
    assert_eq!(parse_size("400").expect("N"), (400, 400));
    assert_eq!(parse_size("569x567").expect("WxH"), (569, 567));
    for bad in ["10y10", "x5", "-3", ""] {
        assert!(matches!(parse_size(bad), Err(SolveBenchError::Size(s)) if s == bad), "{bad}");
    }
}

#[test]
fn the_median_is_the_middle_value_and_the_upper_of_two() {
    assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
    assert_eq!(median(vec![4.0, 1.0]), 4.0);
    assert_eq!(median(Vec::new()), 0.0);
}

#[test]
fn a_truth_folder_reads_its_maps_in_name_order_and_refuses_an_empty_one() {
    let dir = tempfile::tempdir().expect("tempdir");
    assert!(matches!(read_truths(dir.path()), Err(TruthsError::Empty { .. })));
    std::fs::write(dir.path().join("b.map"), "##\n..\n").expect("write");
    std::fs::write(dir.path().join("a.map"), "#.\n#.\n").expect("write");
    std::fs::write(dir.path().join("notes.txt"), "not a map").expect("write");
    let truths = read_truths(dir.path()).expect("two maps");
    let names: Vec<&str> = truths.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["a", "b"]);
    assert_eq!(truths[0].1, parse("#.\n#.\n").expect("map"));
    assert!(matches!(read_truths(&dir.path().join("missing")), Err(TruthsError::ReadDir { .. })));
}

#[test]
fn a_real_bench_refuses_an_out_folder_that_would_overwrite_its_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let input_path = dir.path().join("input.map");
    std::fs::write(&input_path, "..\n..\n").expect("write");
    let map: CategoricalMap = parse("..\n..\n").expect("map");
    let bench = Bench {
        name: "office",
        input: &map,
        truth: &map,
        configs: office_configs(2),
        extra: &[],
        notes: Vec::new(),
        sheet_methods: &[],
    };
    let err = bench.check_out(dir.path(), &[&input_path]).expect_err("input.map is a planned file");
    assert_eq!(err.path, dir.path().join("input.map"));
    assert!(bench.check_out(&dir.path().join("elsewhere"), &[&input_path]).is_ok());
}

fn measured(total: f64, optimal: bool) -> Measured {
    Measured {
        ground: total / 2.0,
        lower: 0.0,
        solve: total / 2.0,
        certify: 0.0,
        total,
        peak_mb: 10.0,
        optimal,
        falsified_weight: 42,
        lower_bound: 40,
        offset: 2,
        variables: 7,
        clauses: 9,
        components: 3,
        uncertain: 0.38,
    }
}

#[test]
fn a_scaling_row_shows_medians_and_whether_the_external_solver_agrees() {
    let case = SolveCase {
        width: 100,
        height: 50,
        wall_len: 6,
        seed: 1,
        decompose: true,
        timeout: None,
        backend: Default::default(),
    };
    let runs = [measured(1.0, true), measured(3.0, true), measured(2.0, true)];
    let agrees = External { cost: Some(40), seconds: 1.5, timed_out: false };
    let line = row(&case, &runs, Some(&agrees), 60.0);
    assert!(
        line.starts_with(
            "| 100×50 | 38 % | 6 | on | 1.000 | 0.000 | 1.000 | 2.000 | 10 | 3 | 7 | 9 | 42 | yes | 1.50 | 42 = ours |"
        ),
        "{line}"
    );
    let differs = External { cost: Some(41), ..agrees };
    assert!(row(&case, &runs, Some(&differs), 60.0).ends_with("| 43 ≠ ours |"));
    let timed_out = External { cost: None, seconds: 60.0, timed_out: true };
    assert!(row(&case, &runs, Some(&timed_out), 60.0).ends_with("| timeout after 60 s |"));
    let unproven = [measured(1.0, false)];
    assert!(row(&case, &unproven, None, 60.0).contains("| 40..42 | no | – | – |"));
}

#[test]
fn the_io_report_gives_the_load_overhead_over_a_plain_read() {
    let ms = Duration::from_millis;
    let times = [[ms(100), ms(300), ms(50), ms(20), ms(80)], [ms(120), ms(360), ms(60), ms(30), ms(90)]];
    let text = gridlore::bench::io::report(10, 2, &times);
    assert!(
        text.starts_with("bench io: 10 × 10 = 100 cells, 0.00 GB per map file, 2 threads, median of 2 runs\n"),
        "{text}"
    );
    assert!(text.contains("\nload takes 3.00× the time of a plain read"), "{text}");
    assert_eq!(text.lines().count(), 8);
}
