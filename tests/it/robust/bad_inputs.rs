//! Every file under `tests/bad/` through the real binary: a clear error that
//! names the file (and a position where there is one), exit 1 (2 for usage
//! errors), never a panic, and no output file written. Files a format accepts
//! (BOM, CRLF, no final newline) must succeed.

use std::path::Path;
use std::process::Command;

const BAD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/bad");

/// `(arguments, expected exit code, substrings the output must contain)`.
/// `{OUT}` is an empty temporary folder that must stay empty on failure.
#[rustfmt::skip]
const CASES: &[(&str, i32, &[&str])] = &[
    // .npy mass maps
    ("info empty.npy", 1, &["empty.npy", "magic"]),
    ("info wrong_magic.npy", 1, &["wrong_magic.npy", "magic"]),
    ("info truncated_magic.npy", 1, &["truncated_magic.npy", "magic"]),
    ("info bad_version.npy", 1, &["bad_version.npy", "version 9.0"]),
    ("info truncated_header.npy", 1, &["truncated_header.npy", "truncated header"]),
    ("info huge_header_len.npy", 1, &["huge_header_len.npy", "truncated header"]),
    ("info absurd_shape.npy", 1, &["absurd_shape.npy", "320000000000 data bytes expected"]),
    ("info overflow_shape.npy", 1, &["overflow_shape.npy", "too large"]),
    ("info shape_not_4.npy", 1, &["shape_not_4.npy", "[2, 2, 3]"]),
    ("info shape_2d.npy", 1, &["shape_2d.npy", "[2, 8]"]),
    ("info zero_shape.npy", 1, &["zero_shape.npy", "no cells"]),
    ("info bad_dtype.npy", 1, &["bad_dtype.npy", "<i4"]),
    ("info fortran.npy", 1, &["fortran.npy", "Fortran"]),
    ("info bad_header_dict.npy", 1, &["bad_header_dict.npy", "malformed header"]),
    ("info truncated_data.npy", 1, &["truncated_data.npy", "128 data bytes expected"]),
    ("info trailing_bytes.npy", 1, &["trailing_bytes.npy", "8 bytes after"]),
    ("info nan_mass.npy", 1, &["nan_mass.npy", "cell (1,0)", "NaN"]),
    ("info negative_mass.npy", 1, &["negative_mass.npy", "cell (0,0)", "negative"]),
    ("info sum_not_one.npy", 1, &["sum_not_one.npy", "cell (2,0)", "sum"]),
    ("info infinite_mass.npy", 1, &["infinite_mass.npy", "cell (0,0)"]),
    ("info bad_state_code.npy", 1, &["bad_state_code.npy", "cell (1,0)", "state code 7"]),
    ("solve bad_state_code.npy -o {OUT}/d.npy", 1, &["bad_state_code.npy", "cell (1,0)"]),
    ("info codes_shape_3d.npy", 1, &["codes_shape_3d.npy", "[2, 2, 4]", "uint8"]),
    ("fuse nan_mass.npy sum_not_one.npy -o {OUT}/fused.npy", 1, &["nan_mass.npy", "cell (1,0)"]),
    ("categorize negative_mass.npy -o {OUT}/c.map", 1, &["negative_mass.npy", "cell (0,0)"]),
    ("solve absurd_shape.npy -o {OUT}/d.npy", 1, &["absurd_shape.npy", "truncated"]),
    // ROS maps: YAML and image
    ("info pgm_huge.yaml", 1, &["pgm_huge.pgm", "9999999800000001 pixels expected"]),
    ("info pgm_huge_ascii.yaml", 1, &["pgm_huge_ascii.pgm", "9999999800000001 pixels expected"]),
    ("info pgm_truncated.yaml", 1, &["pgm_truncated.pgm", "16 pixels expected"]),
    ("info pgm_wrong_magic.yaml", 1, &["pgm_wrong_magic.pgm", "P5"]),
    ("info pgm_bad_maxval.yaml", 1, &["pgm_bad_maxval.pgm", "maxval 0"]),
    ("info pgm_above_maxval.yaml", 1, &["pgm_above_maxval.pgm", "pixel (1, 1)", "value 200"]),
    ("info pgm_empty.yaml", 1, &["pgm_empty.pgm", "PGM"]),
    ("info pgm_zero_width.yaml", 1, &["pgm_zero_width.pgm", "no cells"]),
    ("info pgm_bad_header.yaml", 1, &["pgm_bad_header.pgm", "width"]),
    ("info yaml_missing_image.yaml", 1, &["no_such_image.pgm", "does not exist"]),
    ("info yaml_image_is_dir.yaml", 1, &["a_directory.pgm", "directory"]),
    ("info yaml_no_image_key.yaml", 1, &["yaml_no_image_key.yaml", "`image` is missing"]),
    ("info yaml_bad_resolution.yaml", 1, &["yaml_bad_resolution.yaml", "line 3", "fast"]),
    ("info yaml_bad_thresholds.yaml", 1, &["yaml_bad_thresholds.yaml", "free_thresh (0.9)"]),
    ("info yaml_not_key_value.yaml", 1, &["yaml_not_key_value.yaml", "line 8"]),
    ("info yaml_duplicate_key.yaml", 1, &["yaml_duplicate_key.yaml", "line 8", "negate"]),
    ("info yaml_not_utf8.yaml", 1, &["yaml_not_utf8.yaml", "line 1, column 8"]),
    ("info yaml_empty.yaml", 1, &["yaml_empty.yaml", "`image` is missing"]),
    ("info yaml_bad_mode.yaml", 1, &["yaml_bad_mode.yaml", "line 2", "grey"]),
    ("solve pgm_truncated.yaml -o {OUT}/d.yaml", 1, &["pgm_truncated.pgm"]),
    // PNG pictures
    ("info png_empty.png", 1, &["png_empty.png", "PNG"]),
    ("info png_truncated.png", 1, &["png_truncated.png", "PNG"]),
    ("info png_wrong_magic.png", 1, &["png_wrong_magic.png", "PNG"]),
    // a plan without a wall: nothing to align, said once for `align` and the Intel bench alike
    ("align --plan plan_no_walls.png --map good.map -o {OUT}/t.map", 1, &["gridlore::mapping::no_walls", "nothing to align"]),
    // a header claiming 10¹² pixels: refused before any allocation
    ("info png_huge_dims.png", 1, &["png_huge_dims.png", "1000000 × 1000000 cells is too large"]),
    // 2 KB claiming 65535² 16-bit RGBA pixels (34 GB): refused from the header, not an abort
    ("info png_bomb.png", 1, &["png_bomb.png", "decoding it needs 34358689800 bytes"]),
    ("solve png_bomb.png -o {OUT}/d.png", 1, &["png_bomb.png", "decoding it needs"]),
    ("info png_unknown_colour.png", 1, &["png_unknown_colour.png", "pixel (1, 0)", "(0, 255, 0)"]),
    ("convert png_unknown_colour.png -o {OUT}/c.map", 1, &["png_unknown_colour.png", "pixel (1, 0)"]),
    // text maps
    ("info map_empty.map", 1, &["map_empty.map", "no cells"]),
    ("info map_comments_only.map", 1, &["map_comments_only.map", "no cells"]),
    ("info map_ragged.map", 1, &["map_ragged.map", "line 2, column 4", "3 cells"]),
    ("info map_unknown_char.map", 1, &["map_unknown_char.map", "line 2, column 2", "`x`"]),
    ("info map_not_utf8.map", 1, &["map_not_utf8.map", "line 2, column 2", "UTF-8"]),
    ("info map_tab.map", 1, &["map_tab.map", "line 2, column 2"]),
    ("info map_bom.map", 0, &["3 × 2"]),
    ("info map_crlf.map", 0, &["3 × 2"]),
    ("info map_no_final_newline.map", 0, &["3 × 2"]),
    ("solve map_ragged.map -o {OUT}/d.map", 1, &["map_ragged.map", "line 2, column 4"]),
    ("render map_unknown_char.map -o {OUT}/r.png", 1, &["map_unknown_char.map", "line 2, column 2"]),
    ("baseline map_tab.map -o {OUT}/b.map", 1, &["map_tab.map", "line 2, column 2"]),
    // not a file, no file, no format
    ("info a_dir.map", 1, &["a_dir.map", "directory"]),
    ("info does_not_exist.map", 1, &["does_not_exist.map", "does not exist"]),
    ("solve does_not_exist.npy -o {OUT}/d.map", 1, &["does_not_exist.npy", "does not exist"]),
    ("info good.txt", 1, &["good.txt", "no known map format"]),
    // rule programs
    ("check rules_empty.rules", 0, &["0 rules"]),
    ("check rules_bom_crlf.rules", 0, &["1 rules"]),
    ("check rules_not_utf8.rules", 1, &["rules_not_utf8.rules", "line 2, column 21"]),
    ("check rules_syntax.rules", 1, &["rules_syntax.rules:3:1", "expected an expression"]),
    ("check rules_unknown_param.rules", 1, &["rules_unknown_param.rules:1:", "w_nope"]),
    ("check rules_huge_radius.rules", 1, &["rules_huge_radius.rules:2:", "100000"]),
    ("check rules_huge_number.rules", 1, &["rules_huge_number.rules:1:", "too large"]),
    ("check rules_deep.rules", 1, &["rules_deep.rules:2:", "too deeply"]),
    // flat chains: refused past a limit (the checker recurses down the folded tree), not a stack overflow
    ("check rules_long_chain.rules", 1, &["rules_long_chain.rules:3:", "more than 64 operands"]),
    ("check rules_long_product.rules", 1, &["rules_long_product.rules:2:", "more than 64 operands"]),
    ("check rules_minuses.rules", 1, &["rules_minuses.rules:1:", "`-`s nest too deeply"]),
    // an include reads regular files only: a device is refused before it is opened
    ("check rules_include_device.rules", 1, &["cannot include `/dev/zero`", "a character device, not a regular file"]),
    ("check a_dir.map", 1, &["a_dir.map"]),
    ("check does_not_exist.rules", 1, &["does_not_exist.rules"]),
    ("solve --rules rules_syntax.rules good.map -o {OUT}/d.map", 1, &["rules_syntax.rules:3:1"]),
    ("solve --rules rules_hard_violated.rules good.map -o {OUT}/d.map", 1, &["hard rule `a`", "cell (0,0)"]),
    ("compile --rules rules_unknown_param.rules good.map -o {OUT}/d.wcnf", 1, &["w_nope"]),
    ("explain --rules rules_syntax.rules good.map --all {OUT}/why", 1, &["rules_syntax.rules:3:1"]),
    ("solve good.map --set nosuch=3 -o {OUT}/d.map", 1, &["nosuch"]),
    ("solve good.map --set wall_len=-4 -o {OUT}/d.map", 1, &["wall_len"]),
    // bad flags
    ("solve good.map --timeout=-1 -o {OUT}/d.map", 1, &["--timeout"]),
    ("solve good.map --timeout NaN -o {OUT}/d.map", 1, &["--timeout"]),
    ("solve good.map -o {OUT}/nodir/d.map", 1, &["nodir", "does not exist"]),
    ("compile good.map -o {OUT}", 1, &["is a folder"]),
    ("solve --rules rules_weight_overflow.rules good.map -o {OUT}/d.map", 1, &["more than the largest weight", "rule `wall`"]),
    ("compile --rules rules_weight_overflow.rules good.map -o {OUT}/d.wcnf", 1, &["more than the largest weight"]),
    ("solve good.map --set w_default=18446744073709551615 -o {OUT}/d.map", 1, &["more than the largest weight", "rule `default`"]),
    ("solve good.map --timeout=-inf -o {OUT}/d.map", 1, &["--timeout"]),
    ("explain good.map --cell 0,0 --timeout NaN", 1, &["--timeout"]),
    ("solve good.map --sat minisat -o {OUT}/d.map", 2, &["--sat", "cadical"]),
    ("solve good.map --max-memory 2X -o {OUT}/d.map", 2, &["--max-memory", "unknown size unit"]),
    ("solve good.map --threads many -o {OUT}/d.map", 2, &["--threads"]),
    ("explain good.map --cell 9,9", 1, &["cell (9,9) is outside the map"]),
    ("solve good.map -o {OUT}/d.txt", 1, &["d.txt", "no known map format"]),
    ("solve good.map -o good.map", 1, &["refusing to overwrite the input", "good.map"]),
    // a timeout that leaves fused states breaking a hard rule: no map, not a silently wrong one
    ("solve --rules rules_hard_after_timeout.rules map_uncertain.map --timeout 0 --no-decompose -o {OUT}/d.map", 1, &["hard rule `h`", "raise --timeout"]),
    ("solve --rules rules_hard_after_timeout.rules map_uncertain.map -o {OUT}/d.map", 0, &["(optimal)"]),
    // laser logs whose grid would not fit: named by file and line, before any allocation
    ("map-log log_far_pose.log -o {OUT}/m.npy", 1, &["log_far_pose.log", "line 3", "pose (1e300, 0)", "--max-memory"]),
    ("map-log log_two_scans.log --resolution 1e-300 -o {OUT}/m.npy", 1, &["--resolution 1e-300", "log_two_scans.log", "more than"]),
    ("map-log log_two_scans.log --resolution 5e-324 -o {OUT}/m.npy", 1, &["--resolution 5e-324"]),
    ("map-log log_two_scans.log --max-memory 1K -o {OUT}/m.npy", 1, &["more than the 25"]),
    // frames of .npy maps
    ("info stale_frame.npy", 1, &["stale_frame.frame.json", "3 × 2 map", "2 × 1 cells"]),
    ("info bad_frame.npy", 1, &["bad_frame.frame.json", "line 3, column 22", "expected an array of length 3"]),
    ("solve good.map --origin 1,2,3,4 -o {OUT}/d.yaml", 2, &["--origin", "X,Y[,YAW]"]),
    ("solve good.map --resolution=-0.05 -o {OUT}/d.yaml", 1, &["--resolution", "-0.05"]),
];

#[test]
fn every_bad_input_fails_cleanly() {
    let mut failures = Vec::new();
    for (args, expected_code, needles) in CASES {
        let out_dir = tempfile::tempdir().expect("tempdir");
        let out = out_dir.path().display().to_string();
        let argv: Vec<String> = args.split_whitespace().map(|a| a.replace("{OUT}", &out)).collect();
        let before = std::fs::read(Path::new(BAD).join("good.map")).expect("good.map");
        let result = Command::new(env!("CARGO_BIN_EXE_gridlore")).args(&argv).current_dir(BAD).output().expect("run");
        let stderr = String::from_utf8_lossy(&result.stderr);
        let text = format!("{}{stderr}", String::from_utf8_lossy(&result.stdout));
        let code = result.status.code();
        let mut problems = Vec::new();
        if code != Some(*expected_code) {
            problems.push(format!("exit {code:?}, expected {expected_code}"));
        }
        if stderr.contains("panicked") || code == Some(101) {
            problems.push("panicked".into());
        }
        // Messages may wrap, so compare with the line breaks and frame characters folded away.
        let flat = fold(&text);
        for needle in *needles {
            if !flat.contains(&fold(needle)) {
                problems.push(format!("output lacks `{needle}`"));
            }
        }
        let written: Vec<_> = std::fs::read_dir(out_dir.path()).expect("out dir").collect();
        if *expected_code != 0 && !written.is_empty() {
            problems.push(format!("{} file(s) written", written.len()));
        }
        if std::fs::read(Path::new(BAD).join("good.map")).expect("good.map") != before {
            problems.push("good.map was changed".into());
        }
        if !problems.is_empty() {
            failures.push(format!("`gridlore {args}`: {}\n{text}", problems.join("; ")));
        }
    }
    assert!(failures.is_empty(), "{} of {} cases failed:\n{}", failures.len(), CASES.len(), failures.join("\n"));
}

/// Text with whitespace and miette's frame characters removed.
fn fold(text: &str) -> String {
    text.chars().filter(|c| !c.is_whitespace() && !matches!(c, '│' | '·')).collect()
}

/// The corpus holds at least 40 bad inputs, and every file in it is used.
#[test]
fn corpus_is_complete() {
    let mut files: Vec<String> = std::fs::read_dir(BAD)
        .expect("tests/bad")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let used = |f: &str| CASES.iter().any(|(args, _, _)| args.split_whitespace().any(|a| a == f));
    // PGM images are read through the YAML files that name them, frames beside their arrays.
    let unused: Vec<&String> =
        files.iter().filter(|f| !(used(f) || f.ends_with(".pgm") || f.ends_with(".frame.json"))).collect();
    assert!(unused.is_empty(), "files in tests/bad no case uses: {unused:?}");
    assert!(files.len() >= 40, "only {} files", files.len());
}
