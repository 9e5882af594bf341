//! The `eval`, `baseline` and `bench` commands end to end.

use crate::support::cli::gridlore;
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write test map");
    p.to_string_lossy().into_owned()
}

#[test]
fn eval_json_has_exactly_the_paper_keys() {
    let dir = tempfile::tempdir().expect("tempdir");
    // The 3 × 3 case of eval_metrics.rs: CorD = WroD = 0.4, ACC = 0.5.
    let gt = write(dir.path(), "gt.map", "##.\n#..\n...\n");
    let y = write(dir.path(), "y.map", "; a comment\n#?.\n!?.\n.!?\n");
    let d = write(dir.path(), "d.map", "##.\n.#.\n.?.\n");
    let out = gridlore(&["eval", "--input", &y, "--derived", &d, "--truth", &gt, "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let obj = v.as_object().expect("object");
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["acc", "cord", "fn", "fp", "notd", "tn", "tnr", "tp", "tpr", "uncertain", "wrod"]);
    assert_eq!(v["uncertain"], 5);
    assert_eq!(v["cord"], 0.4);
    assert_eq!(v["acc"], 0.5);

    // Nothing derived: ACC undefined is null, not 0.
    let out = gridlore(&["eval", "--input", &y, "--derived", &y, "--truth", &gt, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert!(v["acc"].is_null() && v["tpr"].is_null() && v["tnr"].is_null());
    assert_eq!(v["notd"], 1.0);

    let human = gridlore(&["eval", "--input", &y, "--derived", &d, "--truth", &gt]);
    let text = String::from_utf8_lossy(&human.stdout);
    assert!(text.contains("CorD  40.0 %") && text.contains("5 cells"), "{text}");
}

#[test]
fn eval_reports_shape_mismatch_and_bad_maps() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = write(dir.path(), "a.map", "#.\n");
    let b = write(dir.path(), "b.map", "#.\n..\n");
    let out = gridlore(&["eval", "--input", &a, "--derived", &b, "--truth", &a]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("map shapes differ"), "{err}");

    let bad = write(dir.path(), "bad.map", "#.\n#x\n");
    let out = gridlore(&["eval", "--input", &bad, "--derived", &a, "--truth", &a]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 2, column 2") && err.contains("`x`"), "{err}");
}

#[test]
fn baseline_writes_the_filtered_map_and_protects_its_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let y = write(dir.path(), "y.map", "#???.\n");
    let out_path = dir.path().join("bl.map");
    let out = gridlore(&["baseline", &y, "-o", &out_path.to_string_lossy()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(&out_path).expect("output"), "##?..\n");

    let out = gridlore(&["baseline", &y, "-o", &y]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&y).expect("input"), "#???.\n", "input untouched");
}

#[test]
fn bench_basic_prints_the_table_and_writes_the_output_folder() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out_dir = dir.path().join("out");
    let out = gridlore(&["bench", "basic", "--seeds", "1", "-o", &out_dir.to_string_lossy()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let (table, means) = stdout.split_once("Means over the structures").expect("a means table under the table");
    let rows = table.lines().filter(|l| l.starts_with("| ") && l.contains(" BL ")).count();
    assert_eq!(rows, 8 * 3, "one BL row per structure and level:\n{table}");
    let rows = table.lines().filter(|l| l.starts_with("| ") && l.contains(" BK ")).count();
    assert_eq!(rows, 8 * 3, "one BK row per structure and level:\n{table}");
    let levels: Vec<&str> = means
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| Level"))
        .filter_map(|l| l.split('|').nth(1))
        .collect();
    assert_eq!(levels, [" 5% ", " 5% ", " 15% ", " 15% ", " 25% ", " 25% ", " all ", " all "], "{means}");
    let table = stdout.as_ref();
    // The default wall window is half the 15-cell width, rounded up; `--set` replaces it.
    assert!(table.contains("office rules with wall_len=8 (default wall_len 8"), "{table}");
    for f in ["table.md", "runs.json", "summary.json", "acc_cord.svg", "acc_cord.png", "sheets/door_15_r0.png"] {
        assert!(out_dir.join(f).is_file(), "{f} missing");
    }
    for what in ["input", "truth", "BL", "BK"] {
        assert!(out_dir.join(format!("maps/cross_25_r0_{what}.map")).is_file());
    }
    let img = image::open(out_dir.join("sheets/door_15_r0.png")).expect("png");
    assert!(img.width() > 3 * 15 && img.height() > 15);
}

#[test]
fn bench_accepts_a_folder_of_ground_truths() {
    let dir = tempfile::tempdir().expect("tempdir");
    let truth = "####......\n####......\n..........\n..........\n";
    write(dir.path(), "tiny_room.map", truth);
    let out = gridlore(&["bench", "basic", "--seeds", "2", "--truth-dir", &dir.path().to_string_lossy()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8_lossy(&out.stdout);
    for level in ["5%", "15%", "25%"] {
        assert!(table.contains(&format!("| tiny_room {level} |")), "{table}");
    }

    let empty = tempfile::tempdir().expect("tempdir");
    let out = gridlore(&["bench", "basic", "--truth-dir", &empty.path().to_string_lossy()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no `.map` files"));
}

#[test]
fn bench_basic_passes_overrides_to_bk() {
    let out = gridlore(&["bench", "basic", "--seeds", "1", "--set", "wall_len=15", "--set", "w_empty=7"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("office rules with wall_len=15, w_empty=7"), "{table}");
    // An unknown parameter is the loader's error, exit 1.
    let out = gridlore(&["bench", "basic", "--seeds", "1", "--set", "no_such=3"]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn bench_rejects_malformed_overrides() {
    // A usage error like every other command's malformed `--set`: exit 2, nothing run.
    let out = gridlore(&["bench", "basic", "--seeds", "1", "--set", "wall_len"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("expected NAME=VALUE, found `wall_len`"), "{stderr}");
    assert!(out.stdout.is_empty());
}
