//! What each command prints, byte for byte, as insta snapshots: standard
//! output, standard error and the exit code. Times and the temporary folder
//! are masked; everything else (tables, JSON, diagnostics) must stay as it is.

use crate::support::cli::gridlore;

/// Runs the commands in order (later ones may read what earlier ones wrote
/// into `TMP`) and snapshots each under its name.
fn snapshot_all(commands: &[(&str, &[&str])]) {
    let dir = tempfile::tempdir().expect("tempdir");
    let tmp = dir.path().to_str().expect("UTF-8 temp path").to_owned();
    for (name, args) in commands {
        let args: Vec<String> = args.iter().map(|a| a.replace("TMP", &tmp)).collect();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = gridlore(&args);
        let text = format!(
            "$ gridlore {}\n--- exit {}\n--- stdout\n{}--- stderr\n{}",
            args.join(" "),
            o.status.code().map_or_else(|| "signal".to_owned(), |c| c.to_string()),
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        insta::assert_snapshot!(format!("cli__{name}"), mask(&text.replace(&tmp, "[TMP]")));
    }
}

/// The times: the `seconds:` line of the text summary and the `"seconds"` object of the JSON.
fn mask(text: &str) -> String {
    let mut out: Vec<String> = Vec::new();
    for line in text.split('\n') {
        if line.starts_with("seconds: ") {
            out.push("seconds: [masked]".to_owned());
            continue;
        }
        let mut line = line.to_owned();
        if let Some(start) = line.find("\"seconds\":{") {
            if let Some(len) = line[start..].find('}') {
                line.replace_range(start..=start + len, "\"seconds\":[masked]");
            }
        }
        out.push(line);
    }
    out.join("\n")
}

#[test]
fn the_derivation_commands() {
    snapshot_all(&[
        ("info", &["info", "examples/office.map"]),
        ("info_json", &["info", "--json", "examples/office.map"]),
        ("solve", &["solve", "examples/office.map", "-o", "TMP/d.map"]),
        ("solve_json", &["solve", "examples/office.map", "--json", "-o", "TMP/d.png"]),
        ("solve_roads", &["solve", "examples/road.map", "--rules", "rules/roads.rules", "-o", "TMP/road.yaml"]),
        ("compile", &["compile", "examples/office.map", "-o", "TMP/office.wcnf"]),
        ("explain_cell", &["explain", "examples/office.map", "--cell", "120,90"]),
        (
            "eval",
            &[
                "eval",
                "--input",
                "examples/office.map",
                "--derived",
                "TMP/d.map",
                "--truth",
                "examples/office_truth.map",
            ],
        ),
        ("show_cell", &["show", "--rules", "rules/office.rules", "examples/office.map", "--cell", "120,90"]),
        ("show_map", &["show", "--rules", "tests/lang/ok/regions.rules", "examples/office.map"]),
    ]);
}

#[test]
fn the_rule_commands() {
    snapshot_all(&[
        ("check_clean", &["check", "rules/furniture.rules"]),
        ("check_errors", &["check", "tests/lang/err/type_mismatch.rules"]),
        ("check_json", &["check", "--format", "json", "tests/lang/err/unknown_names.rules"]),
        ("show", &["show", "rules/office.rules"]),
        ("bad_override", &["solve", "examples/office.map", "--set", "wall_len=long", "-o", "TMP/x.map"]),
    ]);
}

#[test]
fn bad_input_is_one_clear_error() {
    snapshot_all(&[
        ("ragged_map", &["solve", "tests/bad/map_ragged.map", "-o", "TMP/x.map"]),
        ("missing_map", &["info", "tests/bad/no_such_map.map"]),
        ("unknown_extension", &["solve", "examples/office.map", "-o", "examples/x.txt"]),
        ("output_is_input", &["convert", "examples/office.map", "-o", "examples/office.map"]),
        ("unknown_flag", &["solve", "--frobnicate"]),
    ]);
}
