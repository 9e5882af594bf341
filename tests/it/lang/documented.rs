//! Every check error and warning has a doc line with a snippet that triggers
//! it; each snippet here, in a whole program, reports exactly that code.

use gridlore::check;
use miette::Diagnostic;

/// The codes a program's load reports: the errors', or else the warnings'.
fn codes(source: &str, overrides: &[(&str, &str)]) -> Vec<String> {
    let overrides: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    match check::load("doc.rules", source, &overrides) {
        Ok(checked) => checked.warnings.iter().filter_map(|w| w.code().map(|c| c.to_string())).collect(),
        Err(failure) => {
            failure.related().into_iter().flatten().filter_map(|e| e.code().map(|c| c.to_string())).collect()
        }
    }
}

/// `--set` pairs.
type Overrides = &'static [(&'static str, &'static str)];

/// A rule whose `then` is `body`, after `decls`.
fn rule(decls: &str, head: &str, body: &str) -> String {
    format!("{decls}\nrule r weight 1 {{\n  {head}\n  then {body}\n}}\n")
}

#[test]
fn each_documented_snippet_reports_its_code() {
    let ratio = "param wall_ratio: ratio = 70%";
    let chair = "stencil chair {\n  \"L..L\"\n  \".ff.\"\n  \"L..L\"\n}";
    let cases: Vec<(&str, String, Overrides)> = vec![
        ("unknown_name", rule("", "for some w in lines(wall_lenn)", "cell(here) is empty"), &[]),
        ("unknown_state", rule("", "", "cell(here) is free"), &[]),
        ("assumed_in_guard", rule("", "when cell(here) is empty", "cell(here) is empty"), &[]),
        ("type_mismatch", rule(ratio, "for some w in lines(wall_ratio)", "all(n in w: cell(n) is occupied)"), &[]),
        ("type_mismatch", rule("", "for some w in moore(1)", "cell(here) is empty"), &[]),
        (
            "ratio_above_one",
            rule(
                "param wall_ratio: ratio = 120%",
                "when count(n in moore(1): fused(n) is empty) >= wall_ratio",
                "cell(here) is empty",
            ),
            &[],
        ),
        (
            "zero_denominator",
            rule(
                "param wall_ratio: ratio = 3/0",
                "when count(n in moore(1): fused(n) is empty) >= wall_ratio",
                "cell(here) is empty",
            ),
            &[],
        ),
        ("weight_not_positive", "rule r weight 0 {\n  then cell(here) is empty\n}\n".to_owned(), &[]),
        ("duplicate_name", rule("param w: weight = 1\nparam w: weight = 1", "", "cell(here) is empty"), &[]),
        (
            "ragged_stencil",
            rule(
                "stencil s {\n  \"L..L\"\n  \"L.L\"\n}",
                "for some p in placements(s on L)",
                "all(n in p.L: cell(n) is occupied)",
            ),
            &[],
        ),
        (
            "stencil_character",
            rule(
                "stencil s {\n  \"L..L\"\n  \".##.\"\n}",
                "for some p in placements(s on L)",
                "all(n in p.L: cell(n) is occupied)",
            ),
            &[],
        ),
        ("empty_stencil", rule("stencil blank {\n  \"...\"\n}", "", "cell(here) is empty"), &[]),
        ("size_out_of_range", rule("", "", "all(n in moore(100000): cell(n) is empty)"), &[]),
        ("size_out_of_range", rule("", "for some w in lines(0)", "cell(here) is empty"), &[]),
        (
            "unknown_group",
            rule(chair, "for some p in placements(chair on L)", "all(n in p.X: cell(n) is occupied)"),
            &[],
        ),
        (
            "binder_outside_rule",
            format!(
                "{}{}",
                rule("", "for some w in lines(5)", "all(n in w: cell(n) is occupied)"),
                "rule other weight 1 {\n  then all(n in w: cell(n) is occupied)\n}\n"
            ),
            &[],
        ),
        ("out_of_scope", rule("", "", "all(m in moore(1): true) and cell(m) is empty"), &[]),
        ("arity", rule("", "", "all(n in moore(1, 2): true)"), &[]),
        ("arity", rule("", "", "all(n in rect(3): true)"), &[]),
        ("misplaced_offset", rule("", "", "all(n in moore(1) at (0, 0): true)"), &[]),
        ("arithmetic_overflow", rule("", "for some w in lines(9223372036854775807 + 1)", "cell(here) is empty"), &[]),
        (
            "division_by_zero",
            rule("param w: int = 4\nparam k: int = 2", "", "all(n in rect(w / (k - k), 1): true)"),
            &[],
        ),
        (
            "unknown_override",
            rule("param wall_len: int = 5", "for some w in lines(wall_len)", "all(n in w: cell(n) is occupied)"),
            &[("wall_lenn", "5")],
        ),
        (
            "override_value",
            rule("param wall_len: int = 5", "for some w in lines(wall_len)", "all(n in w: cell(n) is occupied)"),
            &[("wall_len", "long")],
        ),
        (
            "override_value",
            rule("param w_wall: weight = 10", "", "cell(here) is empty").replace("weight 1", "weight w_wall"),
            &[("w_wall", "0")],
        ),
        (
            "not_linear",
            rule("", "", "count(n in moore(1): cell(n) is empty) * count(n in moore(1): cell(n) is occupied) >= 1"),
            &[],
        ),
        ("not_linear", rule("", "", "count(n in moore(1): cell(n) is empty) / 2 >= 1"), &[]),
        ("misplaced", rule("", "at unknown\n  for each r in regions(unknown, moore, max 4)", "true"), &[]),
        ("misplaced", rule("", "", "all(n in lines(3) around here: true)"), &[]),
        (
            "misplaced",
            "rule r weight count(n in moore(1): fused(n) is empty) {\n  then cell(here) is empty\n}\n".to_owned(),
            &[],
        ),
        ("unused_parameter", rule("param unused: int = 3", "", "cell(here) is empty"), &[]),
        ("never_fires", rule("", "when count(n in moore(1): fused(n) is empty) >= 9", "cell(here) is empty"), &[]),
        (
            "never_holds",
            rule("", "", "count(n in moore(1) except here: cell(n) is empty) > 100% and cell(here) is empty"),
            &[],
        ),
        (
            "outside_range",
            rule("param wall_len: int = 2 in 3..40", "for some w in lines(wall_len)", "cell(here) is empty"),
            &[],
        ),
        (
            "empty_range",
            rule(
                "param wall_ratio: ratio = 70% in 95%..50%",
                "when count(n in moore(1): fused(n) is empty) >= wall_ratio",
                "cell(here) is empty",
            ),
            &[],
        ),
        (
            "override_value",
            rule("param wall_len: int = 5 in 3..40", "for some w in lines(wall_len)", "cell(here) is empty"),
            &[("wall_len", "2")],
        ),
        ("fixed_cells_never_change", rule("", "at occupied", "cell(here) is empty"), &[]),
    ];
    for (code, source, overrides) in cases {
        let found = codes(&source, overrides);
        let want = format!("gridlore::check::{code}");
        assert!(!found.is_empty() && found.iter().all(|c| *c == want), "{want}: got {found:?} for\n{source}");
    }
}
