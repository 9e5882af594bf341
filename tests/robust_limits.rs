//! Resource limits: a job too large for memory fails before grounding with
//! its size estimate; `--timeout` always returns a complete, valid map.

use gridlore::format::{read_categorical, write_categorical};
use gridlore::synth::{office, Uncertainty};
use std::process::{Command, Output};

fn gridlore(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gridlore")).args(args).output().expect("run gridlore")
}

/// Both streams, with whitespace and miette's frame characters removed (messages wrap).
fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
        .chars()
        .filter(|c| !c.is_whitespace() && *c != '│')
        .collect()
}

/// A count over a radius-50 neighbourhood (10,200 cells) at every cell of an
/// unknown 60 × 60 map: about 3,600 · 10,200² counter registers, far beyond any machine.
const HUGE_RULES: &str = "rule wide weight 1 {\n  then count(n in moore(50): cell(n) is empty) >= 50%\n}\n";

#[test]
fn too_large_job_fails_early_with_the_estimate() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rules = dir.path().join("wide.rules");
    std::fs::write(&rules, HUGE_RULES).expect("rules");
    let map = dir.path().join("unknown.map");
    let row = format!("{}\n", "?".repeat(60));
    std::fs::write(&map, row.repeat(60)).expect("map");
    let out = dir.path().join("derived.map");
    let (rules, map, out) = (rules.to_str().expect("path"), map.to_str().expect("path"), out.to_str().expect("path"));
    for extra in [&["--max-memory", "1G"][..], &[][..]] {
        for command in ["solve", "compile", "explain"] {
            let mut args = vec![command, "--rules", rules, map];
            match command {
                "explain" => args.extend(["--all", out]),
                _ => args.extend(["-o", out]),
            }
            args.extend(extra);
            let o = gridlore(&args);
            let t = text(&o);
            assert_eq!(o.status.code(), Some(1), "{command} {extra:?}: {t}");
            assert!(
                (t.contains("mayneedupto") || t.contains("mayneedmorethan")) && t.contains("instances"),
                "{command}: no estimate in {t}"
            );
            assert!(t.contains("--max-memory"), "{command}: no help in {t}");
            if !extra.is_empty() {
                assert!(t.contains("(limit1.0GiB)"), "{command}: {t}");
            }
            assert!(!std::path::Path::new(out).exists(), "{command} wrote an output");
        }
    }
}

/// The default limit honours `ulimit -v`: under 2 GiB of address space it is at most 1 GiB.
#[test]
fn the_default_limit_honours_the_address_space_limit() {
    let dir = tempfile::tempdir().expect("tempdir");
    let input = dir.path().join("office.map");
    write_categorical(&input, &office(1000, 1000, 1, Uncertainty::INTEL_LIKE).fused, None).expect("write map");
    let out = dir.path().join("derived.map");
    let script = format!(
        "ulimit -v 2097152 && exec {} solve {} --set wall_len=23 -o {}",
        env!("CARGO_BIN_EXE_gridlore"),
        input.display(),
        out.display()
    );
    let o = Command::new("sh").args(["-c", &script]).output().expect("sh");
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    let limit = t.split("(limit").nth(1).and_then(|r| r.split("GiB)").next()).and_then(|v| v.parse::<f64>().ok());
    assert!(limit.is_some_and(|l| l <= 1.0), "the limit is not at most 1 GiB: {t}");
    assert!(!out.exists());
}

#[test]
fn a_limit_the_job_fits_in_changes_nothing() {
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/office.map");
    let with = gridlore(&["solve", example, "--json", "--max-memory", "64G"]);
    let without = gridlore(&["solve", example, "--json"]);
    assert!(with.status.success() && without.status.success(), "{}", text(&with));
    let falsified = |o: &Output| {
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
        v["falsified_weight"].as_u64().expect("falsified weight")
    };
    assert_eq!(falsified(&with), falsified(&without));
    let tiny = gridlore(&["solve", example, "--max-memory", "1K"]);
    assert_eq!(tiny.status.code(), Some(1), "the example needs more than 1 KiB: {}", text(&tiny));
}

/// Solves with a timeout and checks the result: exit 0 and a complete map of the input's size.
fn solve_with_timeout(input: &std::path::Path, timeout: &str) -> bool {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("derived.map");
    let args =
        ["solve", input.to_str().expect("path"), "--timeout", timeout, "--json", "-o", out.to_str().expect("path")];
    let o = gridlore(&args);
    assert!(o.status.success(), "timeout {timeout}: {}", text(&o));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    let input_map = read_categorical(input).expect("input");
    let derived = read_categorical(&out).expect("the derived map is a valid map");
    assert_eq!((derived.width(), derived.height()), (input_map.width(), input_map.height()));
    // No cell becomes a conflict it was not (SEMANTICS: no new conflicts), timeout or not.
    for (d, y) in derived.cells().iter().zip(input_map.cells()) {
        assert!(*d != gridlore::map::State::Conflict || *y == gridlore::map::State::Conflict);
    }
    let optimal = summary["optimal"].as_bool().expect("optimal flag");
    let lower = summary["lower_bound"].as_u64().expect("lower bound");
    let falsified = summary["falsified_weight"].as_u64().expect("falsified");
    assert!(lower <= falsified, "the lower bound {lower} is above the cost {falsified}");
    assert!(!optimal || lower == falsified);
    optimal
}

#[test]
fn zero_timeout_returns_a_valid_map_marked_not_proven() {
    let example = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/office.map"));
    let optimal = solve_with_timeout(example, "0.0");
    // With no time at all, nothing can be proven on a map with conflicting rules.
    assert!(!optimal, "a zero timeout cannot prove the optimum");
}

#[test]
fn small_timeout_on_a_large_map_returns_a_valid_map() {
    let dir = tempfile::tempdir().expect("tempdir");
    let input = dir.path().join("office.map");
    let s = office(569, 567, 11, Uncertainty::INTEL_LIKE);
    write_categorical(&input, &s.fused, None).expect("write map");
    for timeout in ["0.05", "0.5"] {
        solve_with_timeout(&input, timeout);
    }
}
