//! The pieces every benchmark shares: sizes, medians, ground-truth folders,
//! refusing to overwrite inputs, the scaling table's rows and the I/O report.

use gridlore::bench::basic::{read_truths, TruthsError};
use gridlore::bench::markdown::median;
use gridlore::bench::real::{office_configs, Bench};
use gridlore::bench::solve::{
    base_of, check_names, parse_size, peer_row, row, verdict, External, Measured, Peer, SolveBenchError, SolveCase,
    Verdict,
};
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
        cpu: total * 1.5,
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

fn case() -> SolveCase {
    SolveCase {
        width: 100,
        height: 50,
        wall_len: 6,
        seed: 1,
        decompose: true,
        timeout: None,
        backend: Default::default(),
        threads: 2,
        tile: 0,
    }
}

/// A run of a peer that printed `o cost` and `s OPTIMUM FOUND` after `seconds`.
fn solved(cost: u64, seconds: f64) -> External {
    External {
        cost: Some(cost),
        seconds,
        cpu: Some(seconds * 0.9),
        peak_mb: Some(30.0),
        timed_out: false,
        optimum_found: true,
        exit_code: Some(0),
    }
}

#[test]
fn a_scaling_row_shows_medians_and_the_ratios_to_the_base() {
    let runs = [measured(1.0, true), measured(3.0, true), measured(2.0, true)];
    let base = base_of(&runs);
    assert_eq!(base, (2.0, 3.0));
    let line = row(&case(), &runs, base);
    assert_eq!(
        line,
        "| 100×50 | 38 % | 6 | gridlore | on | 2 | 3 | 1.000 | 0.000 | 1.000 | 2.000 | 3.000 | 10 | 3 | 7 | 9 | 42 | yes | 1.0× | 1.0× |"
    );
    let off = SolveCase { decompose: false, ..case() };
    let unproven = [measured(8.0, false)];
    assert!(row(&off, &unproven, base).ends_with(
        "| off | 2 | 1 | 4.000 | 0.000 | 4.000 | 8.000 | 12.000 | 10 | 3 | 7 | 9 | 40..42 | no | 4.0× | 4.0× |"
    ));
}

#[test]
fn a_peer_row_says_whether_its_optimum_is_ours_and_how_much_slower_it_is() {
    let ours = measured(2.0, true);
    let base = (2.0, 3.0);
    let runs = [solved(40, 5.0), solved(40, 7.0), solved(40, 6.0)];
    let v = verdict(&ours, &runs, None);
    assert_eq!(v, Verdict::Agrees);
    assert_eq!(
        peer_row(&case(), &ours, base, "rc2-g3", &runs, &v, 120.0),
        "| 100×50 | 38 % | 6 | rc2-g3 | – | – | 3 | – | – | – | 6.000 | 5.400 | 30 | – | – | – | 42 = ours | yes | 3.0× | 1.8× |"
    );

    // Any run with another cost (offset added) is a disagreement, shown loudly.
    let differs = [solved(40, 5.0), solved(41, 5.0)];
    let v = verdict(&ours, &differs, None);
    assert_eq!(v, Verdict::Differs { theirs: 43, ours: 42 });
    assert!(peer_row(&case(), &ours, base, "x", &differs, &v, 120.0).contains("| **differs: 43** (ours 42) | yes |"));

    // Killed at the timeout: the ratios are lower bounds.
    let killed = External { cost: None, timed_out: true, optimum_found: false, exit_code: None, ..solved(0, 120.0) };
    let v = verdict(&ours, &[killed], None);
    assert_eq!(v, Verdict::TimedOut);
    assert!(peer_row(&case(), &ours, base, "x", &[killed], &v, 120.0).ends_with(
        "| 1 | – | – | – | 120.000 | 108.000 | 30 | – | – | – | timeout after 120 s | no | > 60.0× | > 36.0× |"
    ));

    // Not run after a timeout on a smaller map.
    let v = verdict(&ours, &[], Some((50, 50)));
    assert_eq!(v, Verdict::Skipped { width: 50, height: 50 });
    assert!(peer_row(&case(), &ours, base, "x", &[], &v, 120.0)
        .ends_with("| x | – | – | 0 | – | – | – | – | – | – | – | – | – | skipped: timed out on 50×50 | – | – | – |"));

    // A crash, and an exit without a cost.
    let crashed = External { cost: None, optimum_found: false, exit_code: Some(1), ..solved(0, 0.5) };
    let v = verdict(&ours, &[crashed], None);
    assert_eq!(v, Verdict::Failed { code: Some(1) });
    assert!(peer_row(&case(), &ours, base, "x", &[crashed], &v, 120.0).contains("| failed: exit 1 | no |"));
    let silent = External { cost: None, optimum_found: false, ..solved(0, 0.5) };
    assert_eq!(verdict(&ours, &[silent], None), Verdict::NoCost);

    // MaxSAT Evaluation solvers exit 30 after `s OPTIMUM FOUND`.
    let thirty = External { exit_code: Some(30), ..solved(40, 1.0) };
    assert!(!thirty.failed());
    assert_eq!(verdict(&ours, &[thirty], None), Verdict::Agrees);
    assert!(External { exit_code: Some(30), optimum_found: false, ..solved(40, 1.0) }.failed());

    // A cost without the proof is an upper bound: no verdict, unless it beats our optimum.
    let bound = External { optimum_found: false, ..solved(45, 1.0) };
    let v = verdict(&ours, &[bound], None);
    assert_eq!(v, Verdict::NotProven { theirs: 47 });
    assert!(peer_row(&case(), &ours, base, "x", &[bound], &v, 120.0).contains("| 47, not proven | no |"));
    let below = External { optimum_found: false, ..solved(30, 1.0) };
    assert_eq!(verdict(&ours, &[below], None), Verdict::Differs { theirs: 32, ours: 42 });

    // Against unproven bounds 40..42 a cost inside them gets no verdict, one outside differs.
    let bounds = measured(2.0, false);
    assert_eq!(verdict(&bounds, &[solved(39, 1.0)], None), Verdict::OursUnproven);
    assert_eq!(verdict(&bounds, &[solved(41, 1.0)], None), Verdict::Differs { theirs: 43, ours: 42 });
}

#[test]
fn a_peer_is_name_equals_command_or_a_command_named_after_its_first_word() {
    let p = Peer::parse("rc2-g3=python3 bench/peers/rc2.py --solver g3").expect("named");
    assert_eq!((p.name.as_str(), p.command.as_str()), ("rc2-g3", "python3 bench/peers/rc2.py --solver g3"));
    let p = Peer::parse("python3 bench/rc2.py").expect("plain");
    assert_eq!((p.name.as_str(), p.command.as_str()), ("python3", "python3 bench/rc2.py"));
    let p = Peer::parse("/opt/uwr/bin/uwrmaxsat -m").expect("a path");
    assert_eq!(p.name, "uwrmaxsat");
    // `=` after a space belongs to the command.
    let p = Peer::parse("env A=1 solver").expect("env");
    assert_eq!((p.name.as_str(), p.command.as_str()), ("env", "env A=1 solver"));
    for bad in ["=solver", "name=", "name=  ", ""] {
        assert!(matches!(Peer::parse(bad), Err(SolveBenchError::Peer { .. })), "{bad:?}");
    }
    let twice = [Peer::parse("a=x").expect("a"), Peer::parse("b=y").expect("b"), Peer::parse("a=z").expect("a")];
    assert!(matches!(check_names(&twice), Err(SolveBenchError::Peer { arg, .. }) if arg == "a=z"));
    assert!(check_names(&twice[..2]).is_ok());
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
