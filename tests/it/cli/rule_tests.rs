//! `gridlore test`: the shipped rule files pass their own tests, and a wrong
//! expectation or an unreadable one fails with exit code 1.

use crate::support::cli::{flat_text, gridlore};

#[test]
fn every_shipped_rule_file_with_tests_passes_them() {
    let mut tested = 0;
    for entry in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/rules/tests")).expect("rules/tests") {
        let name = entry.expect("entry").file_name().to_string_lossy().into_owned();
        let rules = format!("rules/{name}.rules");
        let o = gridlore(&["test", &rules]);
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{rules}: {}", flat_text(&o));
        assert!(out.contains(" passed, 0 failed") && !out.contains("FAIL"), "{out}");
        tested += 1;
    }
    assert!(tested >= 5, "{tested} rule files tested");
    // Every shipped rule file has its tests.
    for entry in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/rules")).expect("rules") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "rules") {
            let stem = path.file_stem().expect("stem").to_string_lossy().into_owned();
            assert!(path.with_file_name("tests").join(&stem).is_dir(), "rules/tests/{stem}/ is missing");
        }
    }
}

#[test]
fn a_wrong_expectation_fails() {
    let dir = tempfile::tempdir().expect("temp dir");
    let map = dir.path().join("wrong.map");
    std::fs::write(&map, "; expect (2,2) occupied\n; expect (0,0) empty\n.....\n..?..\n.....\n").expect("write");
    let o = gridlore(&["test", "rules/office.rules", map.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(1), "{}", flat_text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("FAIL") && out.contains("(2,2) occupied: derived empty"), "{out}");
    assert!(out.contains("pass") && out.contains("1 passed, 1 failed"), "{out}");
}

#[test]
fn an_unreadable_expectation_is_an_error_at_its_place() {
    let dir = tempfile::tempdir().expect("temp dir");
    let map = dir.path().join("bad.map");
    std::fs::write(&map, ".....\n; expect (2,2) ocupied\n").expect("write");
    let o = gridlore(&["test", "rules/office.rules", map.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(1));
    let text = flat_text(&o);
    assert!(text.contains("bad.map:2:16") && text.contains("`ocupied`isnotastate"), "{text}");
}

#[test]
fn check_reads_standard_input() {
    use std::io::Write as _;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_gridlore"))
        .args(["check", "-"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run gridlore");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(b"include office\nrule extra weight 1 {\n  then cell(here) is emty\n}\n")
        .expect("write");
    let o = child.wait_with_output().expect("wait");
    assert_eq!(o.status.code(), Some(1));
    let text = flat_text(&o);
    assert!(text.contains("<stdin>:3:") && text.contains("didyoumean`empty`?"), "{text}");
}

#[test]
fn several_rules_files_are_each_tested_with_their_own_maps() {
    let o = gridlore(&["test", "rules/roads.rules", "rules/furniture.rules"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", flat_text(&o));
    let roads = out.find("rules/roads.rules\n").expect("the roads header");
    let furniture = out.find("rules/furniture.rules\n").expect("the furniture header");
    assert!(roads < furniture, "{out}");
    assert!(out.contains("rules/tests/roads/") && out.contains("rules/tests/furniture/"), "{out}");
    assert!(out.contains(", 0 failed (2 rules files,"), "{out}");
    // A rules file among maps is neither: said so, not "has no `; expect` line".
    let o = gridlore(&["test", "rules/roads.rules", "rules/tests/roads/road.map", "rules/furniture.rules"]);
    assert_eq!(o.status.code(), Some(1));
    let text = flat_text(&o);
    assert!(text.contains("`rules/furniture.rules`isarulesfileamongthemaps"), "{text}");
}
