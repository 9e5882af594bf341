//! Running the built command: the one runner every CLI test uses.

use std::process::{Command, Output};

/// Runs the built `gridlore` with `args` in the package folder, so that
/// relative paths name the repository's files.
pub fn gridlore(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gridlore"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run gridlore")
}

/// Both streams, with whitespace and miette's frame characters removed, so
/// that assertions do not depend on where a message wraps.
pub fn flat_text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
        .chars()
        .filter(|c| !c.is_whitespace() && *c != '│')
        .collect()
}

/// Runs `gridlore` with `args` and fails the test, with its stderr, unless it succeeds.
pub fn succeed(args: &[&str]) -> Output {
    let out = gridlore(args);
    assert!(out.status.success(), "gridlore {}: {}", args.join(" "), String::from_utf8_lossy(&out.stderr));
    out
}

/// A path as an argument.
pub fn arg(p: &std::path::Path) -> String {
    p.display().to_string()
}
