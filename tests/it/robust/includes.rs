//! What `include "PATH"` may read on the command line: regular files of at most
//! `MAX_INCLUDE_BYTES`; a FIFO or a device is refused before it is opened (opening a
//! FIFO blocks until a writer comes), and a file past the limit is refused unread.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// `gridlore check FILE`, killed (and the test failed) if it has not ended after 60 s.
fn check_within_a_minute(file: &Path) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gridlore"))
        .arg("check")
        .arg(file)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start");
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("`gridlore check {}` still runs after 60 s (blocked on the include?)", file.display());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

#[test]
fn a_fifo_is_refused_without_blocking() {
    let dir = tempfile::tempdir().expect("scratch");
    let fifo = dir.path().join("pipe.rules");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    let root = dir.path().join("main.rules");
    std::fs::write(&root, "include \"pipe.rules\"\n").expect("write");
    let out = check_within_a_minute(&root);
    assert_eq!(out.status.code(), Some(1));
    let text = crate::support::cli::flat_text(&out);
    assert!(text.contains("cannotinclude`pipe.rules`") && text.contains("isaFIFO,notaregularfile"), "{text}");
}

#[test]
fn a_file_past_the_limit_is_refused_and_one_at_the_limit_read() {
    let dir = tempfile::tempdir().expect("scratch");
    let limit = gridlore::check::MAX_INCLUDE_BYTES as usize;
    // A comment of exactly the limit is a valid (empty) program; one byte more is refused.
    let at_limit = format!("#{}\n", "x".repeat(limit - 2));
    std::fs::write(dir.path().join("big.rules"), &at_limit).expect("write");
    let root = dir.path().join("main.rules");
    std::fs::write(&root, "include \"big.rules\"\n").expect("write");
    let out = check_within_a_minute(&root);
    assert_eq!(out.status.code(), Some(0), "{}", crate::support::cli::flat_text(&out));
    std::fs::write(dir.path().join("big.rules"), format!("{at_limit} ")).expect("write");
    let out = check_within_a_minute(&root);
    assert_eq!(out.status.code(), Some(1));
    let text = crate::support::cli::flat_text(&out);
    assert!(text.contains(&format!("islargerthan{limit}bytes")), "{text}");
}

#[test]
fn a_program_of_builtin_includes_reads_no_file() {
    use gridlore::check::{analyse_roots, Includes, Root};
    let dir = tempfile::tempdir().expect("scratch");
    let secret = dir.path().join("secret.rules");
    std::fs::write(&secret, "param leaked: int = 1\n").expect("write");
    let text = format!("include \"{}\"\ninclude office\n", secret.display());
    let files = Root::text("page.rules", text.clone());
    assert!(analyse_roots(&[files], &[]).1.is_ok(), "read as a file on the command line");
    let page = Root { includes: Includes::Builtin, ..Root::text("page.rules", text) };
    let (sources, result) = analyse_roots(&[page], &[]);
    let failure = result.expect_err("refused");
    let messages: Vec<String> = failure.diagnostics().iter().map(|d| d.to_string()).collect();
    assert_eq!(messages.len(), 1, "{messages:?}");
    assert!(messages[0].contains("may include only the shipped programs"), "{messages:?}");
    // Neither the file's text nor its existence shows: a missing file gives the same answer.
    assert_eq!(sources.files().len(), 2, "the page and the office program only");
    let missing = format!("include \"{}\"\n", dir.path().join("none.rules").display());
    let (_, other) = analyse_roots(&[Root { includes: Includes::Builtin, ..Root::text("page.rules", missing) }], &[]);
    let other: Vec<String> = other.expect_err("refused").diagnostics().iter().map(|d| d.to_string()).collect();
    assert_eq!(other.len(), 1);
    assert_eq!(other[0].replace("none.rules", "secret.rules"), messages[0]);
}
