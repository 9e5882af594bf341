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
    assert!(tested >= 3, "{tested} rule files tested");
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
