//! The solve-side commands through the real binary: solve, compile, explain,
//! show --cell and the no-argument run, on the shipped examples.

use crate::support;

use crate::support::cli::gridlore;
use std::path::Path;
use std::process::Output;

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn ok(args: &[&str]) -> String {
    let o = gridlore(args);
    assert!(o.status.success(), "{args:?} failed: {}", String::from_utf8_lossy(&o.stderr));
    stdout(&o)
}

fn read_map(path: &Path) -> gridlore::map::CategoricalMap {
    gridlore::format::read_categorical(path).expect("derived map")
}

#[test]
fn no_arguments_solve_the_shipped_example() {
    let out = ok(&[]);
    assert!(out.contains("examples/office.map: 240 × 180 cells"), "{out}");
    assert!(out.contains("(optimal)"), "{out}");
    // Scored against the shipped ground truth, next to the baseline.
    assert!(out.contains("against the ground truth (examples/office_truth.map)"), "{out}");
    let accuracy = |method: &str| -> u32 {
        let line = out.lines().find(|l| l.split_whitespace().take(2).eq([method, "derived"])).expect("a score line");
        let tail = line.rsplit("accuracy ").next().expect("accuracy");
        tail.trim_end_matches(" %").parse().expect("a percentage")
    };
    assert!(accuracy("gridlore") > accuracy("baseline"), "{out}");
}

#[test]
fn solve_writes_figure_3b_and_a_json_summary() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("fig3b.map");
    let text = ok(&["solve", "examples/fig1/fig1d.map", "-o", out.to_str().expect("path"), "--json"]);
    assert_eq!(read_map(&out), support::map_from_rows(&["....#", "....#", "....#", "#####", "....#"]));
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    for key in ["satisfied_weight", "falsified_weight", "optimal", "instances", "variables", "clauses", "components"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for stage in ["ground", "lower", "solve", "write"] {
        assert!(v["seconds"][stage].is_number(), "missing seconds.{stage}");
    }
    assert_eq!(v["falsified_weight"], 8);
    assert_eq!(v["optimal"], true);
    let per_rule: Vec<(String, u64)> = v["per_rule"]
        .as_array()
        .expect("per_rule")
        .iter()
        .map(|r| (r["rule"].as_str().expect("rule").to_owned(), r["falsified_weight"].as_u64().expect("weight")))
        .collect();
    assert_eq!(
        per_rule,
        vec![("default".into(), 3), ("empty".into(), 5), ("wall".into(), 0), ("unexplored".into(), 0)]
    );
}

#[test]
fn solve_refuses_to_overwrite_its_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let map = dir.path().join("in.map");
    std::fs::copy("examples/fig1/fig1d.map", &map).expect("copy");
    let before = std::fs::read(&map).expect("read");
    let o = gridlore(&["solve", map.to_str().expect("path"), "-o", map.to_str().expect("path")]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(std::fs::read(&map).expect("read"), before);
}

#[test]
fn compile_writes_a_wcnf_whose_optimum_is_the_solved_weight() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (format, header) in [("wcnf", None), ("wcnf-old", Some("p wcnf "))] {
        let path = dir.path().join(format!("office.{format}"));
        let text = ok(&["compile", "examples/office.map", "-o", path.to_str().expect("path"), "--format", format]);
        assert!(text.contains("hard clauses"), "{text}");
        let wcnf = std::fs::read_to_string(&path).expect("wcnf");
        assert!(wcnf.contains("c var 1 = "), "variable names are in comments");
        if let Some(h) = header {
            assert!(wcnf.lines().any(|l| l.starts_with(h)));
            continue;
        }
        let solved: serde_json::Value =
            serde_json::from_str(&ok(&["solve", "examples/office.map", "--json"])).expect("json");
        let optimum = support::wpm1::optimum(&support::wpm1::parse(&wcnf));
        assert_eq!(Some(optimum), solved["falsified_weight"].as_u64());
    }
    let names = dir.path().join("names.txt");
    let path = dir.path().join("named.wcnf");
    ok(&["compile", "examples/fig1/fig1d.map", "-o", path.to_str().expect("p"), "--names", names.to_str().expect("p")]);
    let names = std::fs::read_to_string(names).expect("names");
    assert!(names.lines().any(|l| l == "3 e(1,3)" || l.ends_with(" e(1,3)")), "{names}");
}

#[test]
fn explain_a_cell_and_every_changed_cell() {
    let text = ok(&["explain", "examples/fig1/fig1d.map", "--cell", "2,1"]);
    assert!(text.contains("cell (2,1): fused unknown, derived occupied"), "{text}");
    assert!(text.contains("wall at (2,1), weight 10: satisfied"), "{text}");
    assert!(text.contains("empty     costs 5 more weight"), "{text}");
    let dir = tempfile::tempdir().expect("tempdir");
    let prefix = dir.path().join("why");
    ok(&["explain", "examples/fig1/fig1d.map", "--all", prefix.to_str().expect("path")]);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(prefix.with_extension("json")).expect("json")).expect("parse");
    assert_eq!(json.as_array().expect("array").len(), 3);
    // The picture: each changed cell in its rule's colour (at --scale 4 a 4 × 4 square), and a legend.
    ok(&["explain", "examples/fig1/fig1d.map", "--all", prefix.to_str().expect("path"), "--scale", "4"]);
    let img = image::open(prefix.with_extension("png")).expect("png").to_rgb8();
    assert!(img.height() > 20 + 12, "a legend under the 5 × 5 map");
    let wall = gridlore::render::decisions::rule_colour(2);
    for d in json.as_array().expect("array") {
        let (x, y) = (d["cell"][0].as_u64().expect("x") as u32, d["cell"][1].as_u64().expect("y") as u32);
        if d["rule"] == "wall" {
            for (dx, dy) in [(0, 0), (3, 3)] {
                assert_eq!(img.get_pixel(4 * x + dx, 4 * (4 - y) + dy).0, wall, "cell ({x},{y})");
            }
        }
    }
    let legend_row = (20..img.height()).any(|py| (0..img.width()).any(|px| img.get_pixel(px, py).0 == wall));
    assert!(legend_row, "the wall rule's swatch in the legend");
    let outside = gridlore(&["explain", "examples/fig1/fig1d.map", "--cell", "9,9"]);
    assert_eq!(outside.status.code(), Some(1));
}

#[test]
fn show_prints_the_clauses_of_a_cell() {
    let text = ok(&["show", "examples/fig1/fig1d.map", "--cell", "4,0"]);
    assert!(text.contains("rule wall at (4,0), soft, weight 10"), "{text}");
    assert!(text.contains("formula: (¬e(4,0) ∧ o(4,0))"), "{text}");
    assert!(text.contains("¬t8 ∨ o(4,0)") || text.contains("∨ o(4,0)"), "{text}");
}

#[test]
fn furniture_rules_restore_the_missing_leg_and_the_desk() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("chairs.map");
    ok(&["solve", "--rules", "rules/furniture.rules", "examples/chairs.map", "-o", out.to_str().expect("path")]);
    let d = read_map(&out);
    use gridlore::map::{Cell, State};
    assert_eq!(*d.get(Cell::new(4, 4)), State::Occupied, "the fourth chair leg");
    assert_eq!(*d.get(Cell::new(9, 3)), State::Occupied, "the unseen desk cell");
    assert_eq!(*d.get(Cell::new(10, 2)), State::Occupied, "the conflicting desk cell");
}

#[test]
fn road_rules_close_the_boundaries_and_clear_the_lanes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("road.map");
    ok(&["solve", "--rules", "rules/roads.rules", "examples/road.map", "-o", out.to_str().expect("path")]);
    let d = read_map(&out);
    use gridlore::map::{Cell, State};
    for (x, y) in [(5, 14), (12, 14), (18, 14), (6, 10), (16, 4)] {
        assert_eq!(*d.get(Cell::new(x, y)), State::Occupied, "boundary gap ({x},{y})");
    }
    for (x, y) in [(9, 12), (10, 12), (18, 3)] {
        assert_eq!(*d.get(Cell::new(x, y)), State::Empty, "lane cell ({x},{y})");
    }
}

#[test]
fn maxsat_solves_a_wcnf_file_with_the_evaluation_output() {
    let out = ok(&["maxsat", "tests/regressions/wcnf/oll-lost-weight.wcnf"]);
    let lines: Vec<&str> = out.lines().filter(|l| !l.starts_with('c')).collect();
    assert_eq!(lines[..2], ["o 36", "s OPTIMUM FOUND"], "{out}");
    let model = lines[2].strip_prefix("v ").expect("a v line");
    assert!(model.chars().all(|c| c == '0' || c == '1'), "{out}");
    // The model satisfies every hard clause and costs what `o` says.
    let text = std::fs::read_to_string("tests/regressions/wcnf/oll-lost-weight.wcnf").expect("file");
    let holds = |l: i64| model.as_bytes()[l.unsigned_abs() as usize - 1] == if l > 0 { b'1' } else { b'0' };
    let mut cost = 0;
    for line in text.lines().filter(|l| !l.starts_with('c')) {
        let tokens: Vec<i64> = line.split_whitespace().skip(1).map(|t| t.parse().expect("lit")).collect();
        let satisfied = tokens.iter().take_while(|l| **l != 0).any(|l| holds(*l));
        if line.starts_with('h') {
            assert!(satisfied, "hard clause `{line}` is false");
        } else if !satisfied {
            cost += line.split_whitespace().next().and_then(|w| w.parse::<u64>().ok()).expect("weight");
        }
    }
    assert_eq!(cost, 36);
}

/// An empty hard clause touches no variable, so no component carries it:
/// with decomposition (the default) it once went missing and the file was
/// reported `UNKNOWN` with a model instead of unsatisfiable.
#[test]
fn an_empty_hard_clause_is_unsatisfiable_with_and_without_decomposition() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("empty.wcnf");
    std::fs::write(&path, "h 0\n1 1 0\nh 1 2 0\n").expect("write");
    let path = path.to_str().expect("utf-8");
    for extra in [&[][..], &["--no-decompose"][..]] {
        let mut args = vec!["maxsat", path];
        args.extend_from_slice(extra);
        let out = ok(&args);
        let verdict: Vec<&str> = out.lines().filter(|l| l.starts_with("s ") || l.starts_with("o ")).collect();
        assert_eq!(verdict, ["s UNSATISFIABLE"], "{extra:?}: {out}");
    }
}

#[test]
fn maxsat_reports_a_bad_file_with_its_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("bad.wcnf");
    std::fs::write(&path, "h 1 2 0\n3 1 zwei 0\n").expect("write");
    let o = gridlore(&["maxsat", path.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("line 2, column 5"), "{err}");
}

#[test]
fn completions_and_manual_page_are_printed() {
    for shell in ["bash", "zsh", "fish", "powershell"] {
        let script = ok(&["completions", shell]);
        assert!(script.contains("maxsat") && script.contains("solve"), "{shell}: {script}");
    }
    let page = ok(&["man"]);
    assert!(page.starts_with(".ie") && page.contains(".TH gridlore 1"), "{page}");
}

/// Timeouts beyond what the clock can add mean no timeout; thread counts above
/// the machine's cores are capped with a warning. None of them may panic.
#[test]
fn numbers_at_the_edge_are_no_panic() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("d.map");
    let out = out.to_str().expect("utf-8");
    for timeout in ["1e19", "9223372036854775807", "18446744073709551616", "1e308", "inf", "0"] {
        let o = gridlore(&["solve", "examples/fig1/fig1d.map", "--timeout", timeout, "-o", out, "--json"]);
        assert!(o.status.success(), "--timeout {timeout}: {}", String::from_utf8_lossy(&o.stderr));
        let report: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
        if timeout != "0" {
            assert_eq!(report["optimal"], true, "--timeout {timeout}");
        }
    }
    let o = gridlore(&["explain", "examples/fig1/fig1d.map", "--cell", "2,1", "--timeout", "1e308"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for threads in ["100000", "4294967296"] {
        let o = gridlore(&["solve", "examples/fig1/fig1d.map", "--threads", threads, "-o", out]);
        assert!(o.status.success(), "--threads {threads}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stderr).contains("warning: --threads"), "--threads {threads}");
    }
}

#[test]
fn explain_why_not_names_the_failed_test_and_by_how_much() {
    let map = "examples/fig1/fig1d.map";
    let why = |cell: &str, rule: &str| ok(&["explain", map, "--cell", cell, "--why-not", rule]);
    // Outside the scope: a fixed cell.
    let text = why("0,0", "wall");
    assert!(
        text.contains("has no instance here") && text.contains("fused empty; the rule applies at uncertain"),
        "{text}"
    );
    // A guard that fails, with the shortfall.
    let text = why("2,1", "unexplored");
    assert!(text.contains("its guard fails on the fused map"), "{text}");
    assert!(text.contains("0 of 8 neighbours fused unknown (needs all): 8 short"), "{text}");
    // An instance falsified on the derived map: the body's count and the cell's state.
    let text = why("2,1", "empty");
    assert!(text.contains("is FALSIFIED on the derived map"), "{text}");
    assert!(text.contains("the cell is assumed occupied (needs empty)"), "{text}");
    // A family: every window's guard, each with its shortfall.
    let text = why("2,1", "wall");
    assert!(text.contains("holds on the derived map"), "{text}");
    let empty = "examples/office.map";
    let text = ok(&["explain", empty, "--cell", "5,5", "--why-not", "wall"]);
    assert!(text.contains("none of the 20 windows `w` in lines of 5"), "{text}");
    assert_eq!(text.matches("short").count(), 20, "{text}");
    // JSON names the verdict.
    let json = ok(&["explain", map, "--cell", "2,1", "--why-not", "unexplored", "--json"]);
    let json: serde_json::Value = serde_json::from_str(&json).expect("json");
    assert_eq!(json["verdict"], "guard");
    // A misspelt rule: an error with a suggestion.
    let o = gridlore(&["explain", map, "--cell", "2,1", "--why-not", "walls"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(support::cli::flat_text(&o).contains("didyoumean`wall`?"), "{}", support::cli::flat_text(&o));
}

#[test]
fn a_violated_hard_rule_lists_its_instances_windows_and_fixed_cells() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rules = dir.path().join("hard.rules");
    std::fs::write(
        &rules,
        "rule wall_hard hard {\n  for some w in lines(5, horizontal)\n  \
         when count(n in w except here: fused(n) is occupied) >= 50%\n  then all(n in w: cell(n) is occupied)\n}\n\
         rule free_hard hard {\n  at conflict\n  then all(n in moore(2): cell(n) is empty)\n}\n",
    )
    .expect("rules");
    let map = dir.path().join("h.map");
    std::fs::write(&map, "#.#?##..\n........\n..!.#...\n").expect("map");
    let o = gridlore(&["solve", map.to_str().expect("path"), "--rules", rules.to_str().expect("path")]);
    assert_eq!(o.status.code(), Some(1));
    let text = support::cli::flat_text(&o);
    assert!(text.contains("hardrules`free_hard`,`wall_hard`cannotholdat2cells:(2,0),(3,2)"), "{text}");
    assert!(text.contains("`wall_hard`at(3,2):"), "{text}");
    assert!(text.contains("fixedagainstit:(1,2)empty"), "{text}");
    assert!(text.contains("`free_hard`at(2,0):"), "{text}");
    assert!(text.contains("fixedagainstit:(4,0)occupied,(0,2)occupied,(2,2)occupied,(4,2)occupied"), "{text}");
}

#[test]
fn mass_rules_read_the_masses_of_a_npy_map() {
    use gridlore::map::{Mass, MassMap};
    let dir = tempfile::tempdir().expect("tempdir");
    // Row 0 (bottom): a free cell, an unknown cell leaning empty, an unknown cell with no lean.
    let masses = MassMap::from_cells(
        3,
        1,
        vec![Mass::new(0.0, 1.0, 0.0, 0.0), Mass::new(0.0, 0.44, 0.05, 0.51), Mass::new(0.0, 0.1, 0.1, 0.8)],
    )
    .expect("shape");
    let npy = dir.path().join("m.npy");
    gridlore::format::write_mass(&npy, &masses, None).expect("write");
    let rules = dir.path().join("lean.rules");
    std::fs::write(
        &rules,
        "rule keep weight 1 {\n  then cell(here) is fused(here)\n}\n\
         rule lean weight 3 {\n  at unknown\n  when mass(here, empty) >= 30% and belief(here, occupied) < 10%\n  \
         then cell(here) is empty\n}\n",
    )
    .expect("rules");
    let out = dir.path().join("d.map");
    let (npy, rules) = (npy.to_str().expect("path"), rules.to_str().expect("path"));
    ok(&["solve", npy, "--rules", rules, "-o", out.to_str().expect("path")]);
    assert_eq!(std::fs::read_to_string(&out).expect("derived").trim(), "..?");
    let why = ok(&["explain", npy, "--rules", rules, "--cell", "2,0", "--why-not", "lean"]);
    assert!(why.contains("mass((2,0), empty) = 0.1 >= 30% fails"), "{why}");
    let why = ok(&["explain", npy, "--rules", rules, "--cell", "1,0", "--why-not", "lean"]);
    assert!(why.contains("mass((1,0), empty) = 0.44 >= 30% holds"), "{why}");
    assert!(why.contains("belief((1,0), occupied) = 0.05 < 10% holds"), "{why}");
    // `show` over the map reads the same masses: one instance of `lean`, at the leaning cell.
    let shown = ok(&["show", "--rules", rules, npy]);
    assert!(shown.contains("rule lean: 1 instances"), "{shown}");
    let cell = ok(&["show", "--rules", rules, npy, "--cell", "1,0"]);
    assert!(cell.contains("rule lean at (1,0)"), "{cell}");
}

#[test]
fn explain_names_priority_levels() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rules = dir.path().join("levels.rules");
    std::fs::write(
        &rules,
        "rule free weight 1000 {\n  then cell(here) is empty\n}\nrule wall weight 1 @ 1 {\n  then cell(here) is occupied\n}\n",
    )
    .expect("rules");
    let rules = rules.to_str().expect("path");
    let text = ok(&["explain", "examples/fig1/fig1d.map", "--rules", rules, "--cell", "2,1"]);
    assert!(text.contains("wall at (2,1), weight 1 @ 1: satisfied"), "{text}");
    assert!(text.contains("free at (2,1), weight 1000: FALSIFIED"), "{text}");
    assert!(text.contains("empty     changes the weight lost per level: @1 +1, @0 -1000"), "{text}");
    let solved = ok(&["solve", "examples/fig1/fig1d.map", "--rules", rules]);
    assert!(solved.contains("falsified weight per priority level: @1 0, @0 3000 (optimal)"), "{solved}");
}

/// `solve -o derived.npy` writes masses: unchanged cells keep their fused
/// masses bit for bit, the changed cell gets m(e) = (1 + r)/2 with r = Δ/(Δ + K)
/// (Δ = 3 − 1 here: `lean` is lost, `keep` won back), the derived `.npy`
/// categorizes to the derived states, and it fuses again with a new map.
#[test]
fn a_derived_npy_carries_masses_and_fuses_again() {
    use gridlore::map::{Mass, MassMap};
    let dir = tempfile::tempdir().expect("tempdir");
    let fused = vec![Mass::new(0.0, 1.0, 0.0, 0.0), Mass::new(0.0, 0.44, 0.05, 0.51), Mass::new(0.1, 0.1, 0.1, 0.7)];
    let masses = MassMap::from_cells(3, 1, fused.clone()).expect("shape");
    let npy = dir.path().join("m.npy");
    gridlore::format::write_mass(&npy, &masses, None).expect("write");
    let rules = dir.path().join("lean.rules");
    std::fs::write(
        &rules,
        "rule keep weight 1 {\n  then cell(here) is fused(here)\n}\n\
         rule lean weight 3 {\n  at unknown\n  when mass(here, empty) >= 30%\n  then cell(here) is empty\n}\n",
    )
    .expect("rules");
    let path = |p: &std::path::Path| p.to_str().expect("path").to_owned();
    let (derived_npy, derived_map) = (dir.path().join("d.npy"), dir.path().join("d.map"));
    for (out, scale) in [(&derived_npy, "4"), (&derived_map, "4")] {
        ok(&["solve", &path(&npy), "--rules", &path(&rules), "-o", &path(out), "--mass-scale", scale]);
    }
    let derived = gridlore::format::read_mass(&derived_npy).expect("derived masses");
    let cells = derived.cells();
    assert_eq!((cells[0], cells[2]), (fused[0], fused[2]), "unchanged cells keep their masses");
    let r = 2.0 / (2.0 + 4.0);
    assert_eq!(cells[1], Mass::new(0.0, (1.0 + r) / 2.0, 0.0, (1.0 - r) / 2.0));
    let categorized = dir.path().join("c.map");
    ok(&["convert", &path(&derived_npy), "-o", &path(&categorized)]);
    assert_eq!(std::fs::read_to_string(&categorized).expect("c"), std::fs::read_to_string(&derived_map).expect("d"));
    let explained = ok(&["explain", &path(&npy), "--rules", &path(&rules), "--cell", "1,0", "--mass-scale", "4"]);
    assert!(
        explained.contains("derived masses: m(e) 0.667, m(Θ) 0.333: going back to unknown alone would lose 2 weight"),
        "{explained}"
    );
    // Later evidence of a wall at the derived free cell: the conjunctive rule weighs both.
    let later = MassMap::from_cells(
        3,
        1,
        vec![Mass::new(0.0, 0.0, 0.0, 1.0), Mass::new(0.0, 0.0, 0.9, 0.1), Mass::new(0.0, 0.0, 0.0, 1.0)],
    )
    .expect("shape");
    let later_npy = dir.path().join("later.npy");
    gridlore::format::write_mass(&later_npy, &later, None).expect("write");
    let refused = dir.path().join("f.npy");
    ok(&["fuse", &path(&derived_npy), &path(&later_npy), "-o", &path(&refused)]);
    let f = gridlore::format::read_mass(&refused).expect("fused again");
    let m = f.cells()[1].0;
    // m(∅) = m₁(e)·m₂(o); m(e) = m₁(e)·m₂(Θ); m(o) = m₁(Θ)·m₂(o); m(Θ) = m₁(Θ)·m₂(Θ).
    let (e, t) = ((1.0 + r) / 2.0, (1.0 - r) / 2.0);
    for (got, want) in m.iter().zip([e * 0.9, e * 0.1, t * 0.9, t * 0.1]) {
        assert!((got - want).abs() < 1e-12, "{m:?}");
    }
    assert_eq!(f.cells()[0], fused[0]);
}
