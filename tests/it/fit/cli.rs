//! `gridlore fit` end to end: the fitted file, its comment block, determinism, errors.

use crate::support::cli::{flat_text, gridlore};
use gridlore::format::write_categorical;
use gridlore::generate::synth::{office, Uncertainty};
use std::path::Path;

/// Two generated maps with their truths in `dir`: `--train` arguments.
fn maps(dir: &Path) -> Vec<String> {
    [5u64, 6]
        .iter()
        .map(|seed| {
            // No unexplored rooms: the rules decide cells on these maps.
            let u = Uncertainty { unexplored: 0.0, conflict: 0.10, scattered: 0.05 };
            let s = office(40, 30, *seed, u);
            let (m, t) = (dir.join(format!("m{seed}.map")), dir.join(format!("t{seed}.map")));
            write_categorical(&m, &s.fused, None).unwrap_or_else(|e| panic!("{e}"));
            write_categorical(&t, &s.truth, None).unwrap_or_else(|e| panic!("{e}"));
            format!("{}:{}", m.display(), t.display())
        })
        .collect()
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

#[test]
fn fit_writes_rules_that_check_with_the_fitted_values_and_the_same_bytes_twice() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let (lib, out_dir) = (dir.path().join("lib"), dir.path().join("out"));
    for d in [&lib, &out_dir] {
        std::fs::create_dir(d).unwrap_or_else(|e| panic!("{e}"));
    }
    std::fs::write(lib.join("base.rules"), gridlore::OFFICE_FIT_RULES).unwrap_or_else(|e| panic!("{e}"));
    let rules = lib.join("mine.rules");
    std::fs::write(&rules, "# my rules\ninclude \"base.rules\"\n").unwrap_or_else(|e| panic!("{e}"));
    let train = maps(dir.path());
    let run = |out: &Path| {
        let mut args = vec!["fit", "--rules"];
        let rules = s(&rules);
        let out = s(out);
        args.push(&rules);
        for t in &train {
            args.extend(["--train", t.as_str()]);
        }
        args.extend(["--only", "w_empty,w_wall", "--rounds", "4", "-o", &out, "--json"]);
        gridlore(&args)
    };
    let (a, b) = (out_dir.join("a.rules"), out_dir.join("b.rules"));
    let first = run(&a);
    assert!(first.status.success(), "{}", flat_text(&first));
    assert!(run(&b).status.success());
    let text = std::fs::read_to_string(&a).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(text.as_bytes(), std::fs::read(&b).unwrap_or_else(|e| panic!("{e}")), "two fits, two texts");

    let summary: serde_json::Value = serde_json::from_slice(&first.stdout).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(summary["objective"], "acc");
    assert!(summary["train"][0]["before"]["correct"].as_u64().is_some_and(|c| c > 0), "the rules decide nothing here");
    assert_eq!(summary["knobs"].as_array().map(Vec::len), Some(2));
    assert!(summary["rounds"].as_u64().is_some_and(|r| (1..=4).contains(&r)));
    // The block, the root's own text, the include rewritten for the new folder, the values as overrides.
    assert!(text.starts_with(gridlore::fit::write::BEGIN), "{text}");
    assert!(text.contains("# my rules\ninclude \"../lib/base.rules\"\n"), "{text}");
    for k in summary["knobs"].as_array().into_iter().flatten() {
        let line =
            format!("override param {} = {}\n", k["name"].as_str().unwrap_or("?"), k["fitted"].as_str().unwrap_or("?"));
        assert!(text.contains(&line), "{line} missing from\n{text}");
        assert!(text.contains(&format!("# {}", k["name"].as_str().unwrap_or("?"))), "{text}");
    }
    // The file checks, and `show` gives the fitted values.
    let shown = gridlore(&["show", &s(&a)]);
    assert!(shown.status.success(), "{}", flat_text(&shown));
    let shown = String::from_utf8_lossy(&shown.stdout);
    for k in summary["knobs"].as_array().into_iter().flatten() {
        let value = k["fitted"].as_str().unwrap_or("?");
        let name = k["name"].as_str().unwrap_or("?");
        assert!(shown.lines().any(|l| l.starts_with(&format!("param {name}: weight = {value} in "))), "{shown}");
    }
    // Fitting the fitted file again replaces its block instead of stacking a second one.
    let again = out_dir.join("c.rules");
    let mut args = vec!["fit".to_string(), "--rules".into(), s(&a)];
    for t in &train {
        args.extend(["--train".into(), t.clone()]);
    }
    args.extend(["--only".into(), "w_empty".into(), "--rounds".into(), "1".into(), "-o".into(), s(&again)]);
    let out = gridlore(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.status.success(), "{}", flat_text(&out));
    let text = std::fs::read_to_string(&again).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(text.matches(gridlore::fit::write::BEGIN).count(), 1, "{text}");
    assert!(!String::from_utf8_lossy(&out.stderr).contains('\u{1b}'), "a progress bar on a pipe");
}

#[test]
fn a_zero_budget_keeps_the_starting_values() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let train = maps(dir.path());
    let out = dir.path().join("f.rules");
    let o = gridlore(&["fit", "--train", &train[0], "--budget", "0", "-o", &s(&out), "--json"]);
    assert!(o.status.success(), "{}", flat_text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(v["stop"], "budget");
    assert_eq!(v["candidates"], 1, "only the starting values are scored");
    for k in v["knobs"].as_array().into_iter().flatten() {
        assert_eq!(k["start"], k["fitted"]);
    }
    let text = std::fs::read_to_string(&out).unwrap_or_else(|e| panic!("{e}"));
    assert!(text.contains("stopped by --budget"), "{text}");
    // Without --rules the office rules with their ranges were fitted: the file is that program.
    assert!(text.contains("include office\n"), "{text}");
    // `-o -`: the same rules on standard output, the JSON summary on standard error.
    let o = gridlore(&["fit", "--train", &train[0], "--budget", "0", "-o", "-", "--json"]);
    assert!(o.status.success(), "{}", flat_text(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout), text);
    let v: serde_json::Value = serde_json::from_slice(&o.stderr).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(v["stop"], "budget");
    assert!(text.contains("override param wall_len = 5 in 3..40"), "{text}");
}

#[test]
fn bad_fits_fail_with_a_clear_error() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let train = maps(dir.path());
    let fixed = dir.path().join("fixed.rules");
    std::fs::write(&fixed, "param w: weight = 2\nrule r weight w { then cell(here) is empty }\n")
        .unwrap_or_else(|e| panic!("{e}"));
    let out = s(&dir.path().join("o.rules"));
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["--rules".into(), s(&fixed), "--train".into(), train[0].clone()], "gridlore::fit::no_ranges"),
        (vec!["--train".into(), "nothing-here".into()], "isnot`MAP:TRUTH`"),
        (
            vec!["--train".into(), train[0].clone(), "--only".into(), "w_nope".into()],
            "gridlore::fit::unknown_parameter",
        ),
        (vec!["--train".into(), train[0].clone(), "--max-cord-loss=-1".into()], "invalid--max-cord-loss"),
    ];
    for (extra, expected) in cases {
        let mut args = vec!["fit".to_string()];
        args.extend(extra);
        args.extend(["-o".into(), out.clone()]);
        let o = gridlore(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", flat_text(&o));
        assert!(flat_text(&o).contains(expected), "{args:?}: {}", flat_text(&o));
        assert!(!Path::new(&out).exists(), "{args:?} wrote a file");
    }
    // The output may not be one of the inputs.
    let rules = dir.path().join("r.rules");
    std::fs::write(&rules, gridlore::OFFICE_FIT_RULES).unwrap_or_else(|e| panic!("{e}"));
    let o = gridlore(&["fit", "--rules", &s(&rules), "--train", &train[0], "-o", &s(&rules)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(flat_text(&o).contains("refusingtooverwrite"), "{}", flat_text(&o));
    assert_eq!(std::fs::read_to_string(&rules).ok().as_deref(), Some(gridlore::OFFICE_FIT_RULES));
    // The built-in office rules declare no range: fitting them says how to add one.
    let builtin = dir.path().join("office.rules");
    std::fs::write(&builtin, gridlore::OFFICE_RULES).unwrap_or_else(|e| panic!("{e}"));
    let o = gridlore(&["fit", "--rules", &s(&builtin), "--train", &train[0], "-o", &out]);
    assert_eq!(o.status.code(), Some(1));
    assert!(flat_text(&o).contains("gridlore::fit::no_ranges"), "{}", flat_text(&o));
}

#[test]
fn a_range_whose_every_probe_fails_is_reported_unsearched_not_converged() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let train = maps(dir.path());
    let rules = dir.path().join("r.rules");
    std::fs::write(&rules, "include office\noverride param wall_len = 5 in 0..100000\n")
        .unwrap_or_else(|e| panic!("{e}"));
    let out = dir.path().join("f.rules");
    let o = gridlore(&["fit", "--rules", &s(&rules), "--train", &train[0], "-o", &s(&out)]);
    assert!(o.status.success(), "{}", flat_text(&o));
    let text = flat_text(&o);
    assert!(text.contains("unsearched") && text.contains("warning:therangeswerenotsearched"), "{text}");
    assert!(text.contains("doesnotcheckwithwall_len=0"), "{text}");
    let written = std::fs::read_to_string(&out).unwrap_or_else(|e| panic!("{e}"));
    assert!(written.contains("not searched: every setting tried besides the start failed"), "{written}");
    // A range that can be searched still converges.
    std::fs::write(&rules, "include office\noverride param wall_len = 5 in 3..9\n").unwrap_or_else(|e| panic!("{e}"));
    let o = gridlore(&["fit", "--rules", &s(&rules), "--train", &train[0], "-o", &s(&out), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(v["stop"], "converged");
}
