//! `gridlore check` and `gridlore show` as a user runs them: exit codes,
//! the JSON document, the built-in program.

fn gridlore(args: &[&str]) -> (i32, String, String) {
    let out = crate::support::cli::gridlore(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn check_without_file_uses_the_built_in_program() {
    let (code, stdout, _) = gridlore(&["check"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("office.rules (built in): 4 rules"), "{stdout}");
}

#[test]
fn check_reports_every_error_and_exits_1() {
    let (code, _, stderr) = gridlore(&["check", "tests/lang/err/unknown_state.rules"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("did you mean `conflict`?"), "{stderr}");
    assert!(stderr.contains("did you mean `occupied`?"), "{stderr}");
}

#[test]
fn warnings_alone_exit_0() {
    let (code, _, stderr) = gridlore(&["check", "tests/lang/ok/warnings.rules"]);
    assert_eq!(code, 0);
    assert!(stderr.contains("parameter `unused` is never used"), "{stderr}");
}

#[test]
fn json_lists_diagnostics_with_positions() {
    let (code, stdout, _) = gridlore(&["check", "--format", "json", "tests/lang/err/unknown_state.rules"]);
    assert_eq!(code, 1);
    let doc: serde_json::Value = serde_json::from_str(&stdout).expect("json");
    assert_eq!(doc["errors"], 2);
    assert_eq!(doc["warnings"], 0);
    let first = &doc["diagnostics"][0];
    assert_eq!(first["severity"], "error");
    assert_eq!(first["code"], "gridlore::check::unknown_state");
    assert_eq!(first["message"], "unknown state `conflcit`");
    assert_eq!(first["line"], 3);
    assert_eq!(first["column"], 16);
    assert_eq!(first["help"], "did you mean `conflict`?");
    assert_eq!(doc["diagnostics"][1]["line"], 4);
}

#[test]
fn json_of_a_clean_program_has_no_diagnostics() {
    let (code, stdout, _) = gridlore(&["check", "--format", "json", "rules/roads.rules"]);
    assert_eq!(code, 0);
    let doc: serde_json::Value = serde_json::from_str(&stdout).expect("json");
    assert_eq!(doc["errors"], 0);
    assert_eq!(doc["diagnostics"], serde_json::json!([]));
}

#[test]
fn set_overrides_are_checked() {
    let (code, _, stderr) = gridlore(&["check", "--set", "wall_lenn=7"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("unknown parameter `wall_lenn`"), "{stderr}");
    assert!(stderr.contains("did you mean `wall_len`?"), "{stderr}");
    let (code, _, _) = gridlore(&["check", "--set", "novalue"]);
    assert_eq!(code, 2, "a malformed --set is a usage error");
}

#[test]
fn show_prints_the_checked_program_with_overrides() {
    let (code, stdout, _) = gridlore(&["show", "--set", "wall_len=9"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("param wall_len: int = 9  # set on the command line"), "{stdout}");
    assert!(stdout.contains("for some w in lines(9, horizontal, vertical, diagonal, antidiagonal)"), "{stdout}");
    // Last, the reach: a wall window of 9 cells through the anchor reads 8 cells away.
    assert!(
        stdout
            .trim_end()
            .lines()
            .last()
            .is_some_and(|l| l.starts_with("# reach: an instance reads the map up to 8 cells")),
        "{stdout}"
    );
    let (code, stdout, _) = gridlore(&["show", "rules/furniture.rules"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("stencil chair {\n  \"LfL\"\n  \"fff\"\n  \"LfL\"\n}"), "{stdout}");
}

#[test]
fn a_missing_file_is_an_error_naming_it() {
    let (code, _, stderr) = gridlore(&["check", "no/such.rules"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("no/such.rules"), "{stderr}");
}

#[test]
fn a_warning_repeated_by_every_conjunct_is_printed_once_with_its_count() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rules = dir.path().join("long.rules");
    let body = vec!["fused(here) is empty"; 400].join(" and ");
    std::fs::write(&rules, format!("rule r weight 1 {{ at uncertain when {body} then cell(here) is empty }}\n"))
        .expect("write");
    let o = crate::support::cli::gridlore(&["check", rules.to_str().expect("path")]);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.matches("can never fire").count(), 2, "the report once, and the count line: {err}");
    assert!(err.contains("400 times in all"), "{err}");
    // The source line (8 KB) is printed once, not 400 times.
    assert!(err.len() < 40_000, "{} bytes", err.len());
    let json = crate::support::cli::gridlore(&["check", rules.to_str().expect("path"), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).expect("JSON");
    assert_eq!(v["warnings"], 400);
}
