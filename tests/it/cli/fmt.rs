//! `gridlore fmt` as a user runs it: `--check` prints a diff and exits 1,
//! files are rewritten in place (an unchanged one is not touched, a link
//! writes its target), `-` goes from standard input to standard output, and
//! a file that does not parse is refused exactly as `check` refuses it.

use crate::support::cli::gridlore;
use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Stdio};

const MESSY: &str = "param k:int=2 # two\nrule  r weight 1{when fused(here) is unknown\nand count(n in moore( k ):fused(n) is empty)>=3 then cell(here) is empty}\n";
const FORMATTED: &str = "\
param k: int = 2   # two

rule r weight 1 {
  when fused(here) is unknown
   and count(n in moore(k): fused(n) is empty) >= 3
  then cell(here) is empty
}
";

fn run(args: &[&str]) -> (i32, String, String) {
    let out = gridlore(args);
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code().unwrap_or(-1), text(&out.stdout), text(&out.stderr))
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temporary path")
}

#[test]
fn check_prints_a_diff_and_exits_1_and_fmt_rewrites_the_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("messy.rules");
    std::fs::write(&file, MESSY).expect("write");
    let (code, stdout, stderr) = run(&["fmt", "--check", path_str(&file)]);
    assert_eq!(code, 1, "{stderr}");
    let name = path_str(&file);
    assert!(stdout.starts_with(&format!("--- {name}\n+++ {name}\n@@ ")), "{stdout}");
    assert!(stdout.contains("\n-rule  r weight 1{when fused(here) is unknown\n"), "{stdout}");
    assert!(stdout.contains("\n+rule r weight 1 {\n+  when fused(here) is unknown\n+   and count("), "{stdout}");
    assert!(stderr.contains("1 of 1 files not in the canonical layout"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).expect("read"), MESSY, "--check writes nothing");

    let (code, stdout, stderr) = run(&["fmt", path_str(&file)]);
    assert_eq!((code, stdout.as_str()), (0, ""), "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).expect("read"), FORMATTED);
    let (code, stdout, _) = run(&["fmt", "--check", path_str(&file)]);
    assert_eq!((code, stdout.as_str()), (0, ""), "formatted now");
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 1, "no temporary file left");
}

#[test]
fn an_unchanged_file_keeps_its_time_and_a_link_writes_its_target() {
    let dir = tempfile::tempdir().expect("tempdir");
    let tidy = dir.path().join("tidy.rules");
    std::fs::write(&tidy, FORMATTED).expect("write");
    let old = std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000_000);
    std::fs::File::options().write(true).open(&tidy).expect("open").set_modified(old).expect("set time");
    let target = dir.path().join("target.rules");
    std::fs::write(&target, MESSY).expect("write");
    let link = dir.path().join("link.rules");
    std::os::unix::fs::symlink("target.rules", &link).expect("symlink");

    let (code, _, stderr) = run(&["fmt", path_str(&tidy), path_str(&link)]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(std::fs::metadata(&tidy).expect("meta").modified().expect("time"), old, "not rewritten");
    assert!(std::fs::symlink_metadata(&link).expect("link").file_type().is_symlink(), "the link stays");
    assert_eq!(std::fs::read_to_string(&target).expect("read"), FORMATTED);
}

/// `gridlore fmt -` with `input` on standard input.
fn fmt_stdin(input: &str) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gridlore"))
        .args(["fmt", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    child.stdin.take().expect("stdin").write_all(input.as_bytes()).expect("write stdin");
    child.wait_with_output().expect("wait")
}

#[test]
fn a_dash_formats_standard_input_to_standard_output() {
    let out = fmt_stdin(MESSY);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout), FORMATTED);
}

#[test]
fn a_file_that_does_not_parse_is_refused_as_check_refuses_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("bad.rules");
    let text = "rule r weight 1 {\n  then cell(here) is\n}\nparam k int = 2\n";
    std::fs::write(&bad, text).expect("write");
    let (fmt_code, fmt_out, fmt_err) = run(&["fmt", path_str(&bad)]);
    let (check_code, _, check_err) = run(&["check", path_str(&bad)]);
    assert_eq!((fmt_code, check_code), (1, 1));
    assert!(fmt_out.is_empty(), "{fmt_out}");
    assert!(fmt_err.contains("has 2 errors") && fmt_err.contains("gridlore::parse::syntax"), "{fmt_err}");
    assert_eq!(fmt_err, check_err, "the same diagnostic as check");
    assert_eq!(std::fs::read_to_string(&bad).expect("read"), text, "left as it was");
    let (code, _, stderr) = run(&["fmt", "--check", path_str(&bad)]);
    assert_eq!(code, 1);
    assert_eq!(stderr, check_err);
}

#[test]
fn the_shipped_programs_pass_fmt_check() {
    let mut args = vec!["fmt".to_string(), "--check".to_string()];
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("rules");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .expect("rules")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "rules"))
        .map(|p| p.display().to_string())
        .collect();
    files.sort();
    assert!(files.len() >= 7, "{files:?}");
    args.extend(files);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, stdout, stderr) = run(&args);
    assert_eq!((code, stdout.as_str()), (0, ""), "{stderr}");
}

#[test]
fn standard_input_may_start_with_a_byte_order_mark_as_a_file_may() {
    let out = fmt_stdin(&format!("\u{feff}{MESSY}"));
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout), FORMATTED);
}

#[test]
fn a_hard_linked_file_is_rewritten_in_place_so_every_name_sees_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (a, b) = (dir.path().join("a.rules"), dir.path().join("b.rules"));
    std::fs::write(&a, MESSY).expect("write");
    std::fs::hard_link(&a, &b).expect("link");
    let (code, _, err) = run(&["fmt", path_str(&a)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read_to_string(&a).expect("a"), FORMATTED);
    assert_eq!(std::fs::read_to_string(&b).expect("b"), FORMATTED, "the other name sees the formatted text");
    use std::os::unix::fs::MetadataExt;
    assert_eq!(std::fs::metadata(&a).expect("meta").nlink(), 2);
}
