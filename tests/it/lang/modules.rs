//! `include`, `override param` and several `--rules`: a program from several
//! files means the same as its files written out one after the other.

use crate::support::cli::{flat_text, gridlore};
use gridlore::check::{self, Root};
use miette::Diagnostic;
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).expect("folder");
    }
    std::fs::write(&path, text).expect("write");
    path
}

fn root(path: &Path) -> Root {
    Root {
        path: Some(path.to_path_buf()),
        ..Root::text(path.display().to_string(), std::fs::read_to_string(path).expect("read"))
    }
}

const POCKET: &str = "param w_pocket: weight = 4\n\
                      rule pocket weight w_pocket * size(r) {\n  \
                      for each r in regions(uncertain, vonneumann, max 40)\n  \
                      when all(n in border(r): fused(n) is empty)\n  then all(n in r: cell(n) is empty)\n}\n";

#[test]
fn included_files_are_their_declarations_in_place() {
    let dir = tempfile::tempdir().expect("temp dir");
    // main includes office and sub/pocket; pocket includes main back (read once) and a shared file.
    let main = write(
        dir.path(),
        "main.rules",
        "include office\ninclude \"sub/pocket.rules\"\noverride param wall_len = 7\noverride param w_pocket = 9\n",
    );
    write(dir.path(), "sub/pocket.rules", &format!("include \"../main.rules\"\ninclude \"shared.rules\"\n{POCKET}"));
    write(dir.path(), "sub/shared.rules", "param unused_here: int = 1\n");
    let included = check::load_roots(&[root(&main)], &[]).expect("loads");
    let written_out = format!(
        "{}\nparam unused_here: int = 1\n{}",
        gridlore::OFFICE_RULES.replace("wall_len: int = 5", "wall_len: int = 7"),
        POCKET.replace("weight = 4", "weight = 9")
    );
    let expected = check::load("written_out.rules", &written_out, &[]).expect("loads");
    assert_eq!(included.program.to_string(), expected.program.to_string());
    assert_eq!(included.sources.files().len(), 4, "main, office, pocket, shared; main not twice");
    // `--set` wins over `override param`.
    let set = check::load_roots(&[root(&main)], &[("wall_len".into(), "9".into())]).expect("loads");
    assert_eq!(set.program.param("wall_len").map(|p| p.value), Some(gridlore::ir::Value::Int(9)));
    // The warning about the parameter nobody uses points into the shared file.
    let w = &included.warnings[0];
    let offset = w.labels().and_then(|mut l| l.next()).map(|l| l.offset()).expect("label");
    let (file, line, _) = included.sources.position(offset).expect("position");
    assert!(file.ends_with("shared.rules") && line == 1, "{file}:{line}");
}

#[test]
fn a_name_declared_in_two_files_shows_both() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mine = write(dir.path(), "mine.rules", "include office\nparam wall_len: int = 3\n");
    let failure = check::load_roots(&[root(&mine)], &[]).expect_err("clash");
    let text = format!("{:?}", miette::Report::new(failure));
    assert!(text.contains("duplicate parameter `wall_len`"), "{text}");
    assert!(text.contains("mine.rules:2:7") && text.contains("office.rules (built in):11:7"), "{text}");
    // The JSON report has both places, each with its file, start and end.
    let o = gridlore(&["check", "--format", "json", mine.to_str().expect("utf-8")]);
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let d = &doc["diagnostics"][0];
    assert_eq!((d["line"].as_u64(), d["column"].as_u64(), d["end_column"].as_u64()), (Some(2), Some(7), Some(15)));
    assert!(d["file"].as_str().is_some_and(|f| f.ends_with("mine.rules")), "{d}");
    let first = &d["related"][0];
    assert_eq!(first["file"], "office.rules (built in)");
    assert_eq!((first["line"].as_u64(), first["end_column"].as_u64()), (Some(11), Some(15)));
}

#[test]
fn includes_that_cannot_be_read_are_errors_at_the_include() {
    let dir = tempfile::tempdir().expect("temp dir");
    let bad = write(dir.path(), "bad.rules", "include \"missing.rules\"\ninclude offce\noverride param nope = 1\n");
    let failure = check::load_roots(&[root(&bad)], &[]).expect_err("errors");
    let codes: Vec<String> =
        failure.related().into_iter().flatten().filter_map(|e| e.code().map(|c| c.to_string())).collect();
    assert_eq!(codes, ["gridlore::check::include_failed", "gridlore::check::unknown_name"], "before checking");
    let text = format!("{:?}", miette::Report::new(failure));
    assert!(text.contains("did you mean `office`?"), "{text}");
    // With the includes fixed, the override of a parameter nobody declares is reported.
    let fixed = write(dir.path(), "fixed.rules", "include office\noverride param wall_lenn = 1\n");
    let text = format!("{:?}", miette::Report::new(check::load_roots(&[root(&fixed)], &[]).expect_err("error")));
    assert!(text.contains("unknown parameter `wall_lenn`") && text.contains("did you mean `wall_len`?"), "{text}");
}

#[test]
fn repeated_rules_flags_read_one_program() {
    let dir = tempfile::tempdir().expect("temp dir");
    let pocket = write(dir.path(), "pocket.rules", POCKET);
    let both = write(dir.path(), "both.rules", &format!("include office\n{POCKET}"));
    let run = |args: &[&str], out: &Path| {
        let mut all = vec!["solve", "examples/office.map", "-o", out.to_str().expect("utf-8")];
        all.extend_from_slice(args);
        let o = gridlore(&all);
        assert!(o.status.success(), "{}", flat_text(&o));
        std::fs::read(out).expect("output")
    };
    let two_flags =
        run(&["--rules", "rules/office.rules", "--rules", pocket.to_str().expect("utf-8")], &dir.path().join("a.map"));
    let one_file = run(&["--rules", both.to_str().expect("utf-8")], &dir.path().join("b.map"));
    assert!(two_flags == one_file, "the same derived map");
    // The second file's rule is part of the program.
    let o = gridlore(&[
        "show",
        "--rules",
        "rules/office.rules",
        "--rules",
        pocket.to_str().expect("utf-8"),
        "examples/office.map",
    ]);
    let report = String::from_utf8_lossy(&o.stdout);
    assert!(report.contains("rule wall: 400 instances") && report.contains("rule pocket: 81 instances"), "{report}");
    // `check` takes several files too, and names them in its summary.
    let o = gridlore(&["check", "rules/office.rules", pocket.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", flat_text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("5 rules, 7 parameters"), "{}", flat_text(&o));
}
