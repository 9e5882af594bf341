//! Resource limits: a job too large for memory stops before grounding (the
//! map alone) or while grounding (the job projected from what is built), with
//! the figures; `--timeout` covers grounding too: it returns a complete, valid
//! map, or fails with `ground::timeout` and writes nothing.

use crate::support::cli::{flat_text as text, gridlore};
use gridlore::format::{read_categorical, write_categorical};
use gridlore::generate::synth::{office, Uncertainty};
use std::process::{Command, Output};

/// A count over a radius-50 neighbourhood (10,200 cells) at every cell of an
/// unknown 60 × 60 map: about 3,600 · 10,200² counter registers, far beyond any machine.
const HUGE_RULES: &str = "rule wide weight 1 {\n  then count(n in moore(50): cell(n) is empty) >= 50%\n}\n";

#[test]
fn too_large_job_stops_while_grounding_with_the_projection() {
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
            // Stopped after the first row: one row of instances already projects past the limit.
            assert!(t.contains("gridlore::ground::too_large"), "{command}: {t}");
            assert!(t.contains("after1of60rows") && t.contains("itwouldnotfit"), "{command}: no figures in {t}");
            assert!(t.contains("--max-memory"), "{command}: no help in {t}");
            if !extra.is_empty() {
                assert!(t.contains("(limit1.0GiB)"), "{command}: {t}");
            }
            assert!(!std::path::Path::new(out).exists(), "{command} wrote an output");
        }
    }
}

/// The default limit honours `ulimit -v`: under 768 MiB of address space it
/// is at most 384 MiB, which this job (about 510 MiB) does not fit in.
#[test]
fn the_default_limit_honours_the_address_space_limit() {
    let dir = tempfile::tempdir().expect("tempdir");
    let input = dir.path().join("office.map");
    write_categorical(&input, &office(1000, 1000, 1, Uncertainty::INTEL_LIKE).fused, None).expect("write map");
    let out = dir.path().join("derived.map");
    let script = format!(
        "ulimit -v 786432 && exec {} solve {} --set wall_len=23 -o {}",
        env!("CARGO_BIN_EXE_gridlore"),
        input.display(),
        out.display()
    );
    let o = Command::new("sh").args(["-c", &script]).output().expect("sh");
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    let limit = t.split("(limit").nth(1).and_then(|r| r.split("MiB)").next()).and_then(|v| v.parse::<f64>().ok());
    assert!(limit.is_some_and(|l| l <= 384.0), "the limit is not at most 384 MiB: {t}");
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

/// Solves with a timeout and checks the result: exit 0 and a complete map of
/// the input's size, whose optimality flag is returned; or, when the timeout
/// cut grounding, `None`, with the timeout error and no file written.
fn solve_with_timeout(input: &std::path::Path, timeout: &str) -> Option<bool> {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("derived.map");
    let args =
        ["solve", input.to_str().expect("path"), "--timeout", timeout, "--json", "-o", out.to_str().expect("path")];
    let o = gridlore(&args);
    if !o.status.success() {
        let t = text(&o);
        assert!(t.contains("gridlore::ground::timeout") && t.contains("raise--timeout"), "timeout {timeout}: {t}");
        assert!(!out.exists(), "timeout {timeout}: a map was written after the timeout cut grounding");
        return None;
    }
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
    Some(optimal)
}

/// A map of `rows` rows of the shipped example (its rows 80 on), in a temporary folder.
fn example_rows(dir: &std::path::Path, rows: usize) -> std::path::PathBuf {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/office.map")).expect("example");
    let lines: Vec<&str> = text.lines().skip(80).take(rows).collect();
    assert_eq!(lines.len(), rows);
    let path = dir.join(format!("rows{rows}.map"));
    std::fs::write(&path, lines.join("\n") + "\n").expect("write map");
    path
}

/// A map of at most 16 rows (`ROWS_PER_CHECK`) is ground whole whatever the
/// clock says; with no time left, solving keeps the fused states.
#[test]
fn zero_timeout_on_a_short_map_returns_a_valid_map_marked_not_proven() {
    let dir = tempfile::tempdir().expect("tempdir");
    let input = example_rows(dir.path(), 16);
    let optimal = solve_with_timeout(&input, "0.0");
    // With no time at all, nothing can be proven on a map with conflicting rules.
    assert_eq!(optimal, Some(false), "a short map is ground whole, and a zero timeout cannot prove the optimum");
}

/// On a taller map the clock is read after 16 rows: a zero timeout stops
/// grounding there, with the figures, and no file is written.
#[test]
fn zero_timeout_stops_grounding_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let input = example_rows(dir.path(), 40);
    let out = dir.path().join("derived.map");
    let o = gridlore(&["solve", input.to_str().expect("path"), "--timeout", "0", "-o", out.to_str().expect("path")]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(t.contains("gridlore::ground::timeout") && t.contains("after16of40rows"), "{t}");
    assert!(t.contains("raise--timeout"), "no help in {t}");
    assert!(!out.exists(), "a map was written after the timeout cut grounding");
}

/// A small timeout on a large map: a complete, valid map when grounding
/// finished in time, otherwise the timeout error and no file; with ample time, the optimum.
#[test]
fn small_timeout_on_a_large_map_returns_a_valid_map_or_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let input = dir.path().join("office.map");
    let s = office(569, 567, 11, Uncertainty::INTEL_LIKE);
    write_categorical(&input, &s.fused, None).expect("write map");
    for timeout in ["0.05", "0.5"] {
        solve_with_timeout(&input, timeout);
    }
    assert_eq!(solve_with_timeout(&input, "600"), Some(true), "ten minutes suffice for this map");
}

/// The old WCNF format's `top` is the total weight plus one: a program
/// weighing exactly `u64::MAX` once wrote `top` 0 (wrapped), so its hard
/// clauses read back as weightless. One below is the most a program may weigh.
#[test]
fn a_program_weighing_u64_max_is_refused_and_one_below_gets_a_top() {
    let dir = tempfile::tempdir().expect("tempdir");
    let map = dir.path().join("heavy.map");
    std::fs::write(&map, "??#\n").expect("map");
    let heavy = "rule a weight 9223372036854775807 {\n  then cell(here) is empty\n}\n";
    let one_more =
        "rule b weight 1 {\n  when count(n in moore(1): fused(n) is occupied) >= 1\n  then cell(here) is empty\n}\n";
    let compile = |rules: &str| {
        let path = dir.path().join("r.rules");
        std::fs::write(&path, rules).expect("rules");
        let out = dir.path().join("o.wcnf");
        let _ = std::fs::remove_file(&out);
        let o = gridlore(&[
            "compile",
            map.to_str().expect("utf-8"),
            "--rules",
            path.to_str().expect("utf-8"),
            "--format",
            "wcnf-old",
            "-o",
            out.to_str().expect("utf-8"),
        ]);
        (o, std::fs::read_to_string(&out).ok())
    };
    // 2 × (2^63 − 1) + 1 = u64::MAX.
    let (o, written) = compile(&format!("{heavy}{one_more}"));
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(text(&o).contains("morethanthelargestweight"), "{}", text(&o));
    assert!(written.is_none(), "nothing written");
    // 2 × (2^63 − 1) = u64::MAX − 1: top is u64::MAX.
    let (o, written) = compile(heavy);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = written.expect("the WCNF");
    let header = text.lines().find(|l| l.starts_with("p wcnf")).expect("header");
    assert!(header.ends_with(&format!(" {}", u64::MAX)), "{header}");
}

/// One scan of 200,000 beams of 40 m crosses its cells 160 million times: mapped within 1.5 GB of address space
/// (the evidence is deduplicated as the beams are cast, not after).
#[test]
fn a_scan_of_many_long_beams_is_mapped_in_bounded_memory() {
    let dir = tempfile::tempdir().expect("tempdir");
    let beams = |n: usize, range: &str| vec![range; n].join(" ");
    let log = dir.path().join("l.log");
    std::fs::write(
        &log,
        format!("FLASER 200000 {} 0 0 0 0 0 0 1 p 1\nFLASER 1 2 0.1 0 0 0 0 0 2 p 2\n", beams(200_000, "40.0")),
    )
    .expect("write log");
    let out = dir.path().join("o.npy");
    let script = format!(
        "ulimit -v 1500000 && exec {} map-log {} -o {} --max-memory 300M",
        env!("CARGO_BIN_EXE_gridlore"),
        log.display(),
        out.display()
    );
    let o = Command::new("sh").args(["-c", &script]).output().expect("sh");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(out.exists());
}
