//! The rule language front end: parse + check never panic, whatever the text
//! and the `--set` overrides. Input: the source, then NUL-separated
//! `NAME=VALUE` overrides.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut parts = text.split('\0');
    let source = parts.next().unwrap_or_default();
    let overrides: Vec<(String, String)> = parts
        .filter_map(|p| p.split_once('='))
        .map(|(n, v)| (n.trim().to_string(), v.trim().to_string()))
        .collect();
    let _ = gridlore::check::analyse(source, &[]);
    if !overrides.is_empty() {
        if let Ok(checked) = gridlore::check::analyse(source, &overrides) {
            // The printer and the rendered diagnostics must not panic either.
            let _ = format!("{:?}", checked.program);
        }
    }
    // The rendered report (miette, with the source attached) must not panic.
    if let Err(report) = gridlore::check::load("fuzz.rules", source, &overrides) {
        let _ = format!("{:?}", miette::Report::new(report));
    }
});
