//! `bench office` and `bench intel` end to end on tiny synthetic inputs: a
//! small floor plan and a CARMEN log simulated in it.

use crate::support::cli::gridlore;
use gridlore::mapping::carmen;
use gridlore::mapping::plan::{classify, PlanStyle};
use gridlore::mapping::simulate::{drive, SimOptions};
use std::path::Path;

/// A 6 m × 4 m building (5 cm pixels): two rooms joined by a door, walls two
/// pixels thick, a grey outside margin of 10 pixels. Rows top-down, as in a PNG.
fn plan_grey() -> (u32, u32, Vec<u8>) {
    let (w, h) = (140u32, 100u32);
    let mut g = vec![190u8; (w * h) as usize];
    for y in 10..h - 10 {
        for x in 10..w - 10 {
            let border = x < 12 || x >= w - 12 || y < 12 || y >= h - 12;
            let inner = (69..71).contains(&x) && !(40..60).contains(&y);
            g[(y * w + x) as usize] = if border || inner { 0 } else { 255 };
        }
    }
    (w, h, g)
}

fn write_plan(dir: &Path) -> std::path::PathBuf {
    let (w, h, g) = plan_grey();
    let path = dir.join("plan.png");
    image::GrayImage::from_raw(w, h, g).expect("plan buffer").save(&path).expect("write plan");
    path
}

/// The scans of a simulated drive through the plan, as a CARMEN log.
fn write_log(dir: &Path) -> std::path::PathBuf {
    let (w, h, g) = plan_grey();
    // classify wants the bottom row first.
    let bottom_up: Vec<u8> = (0..h).rev().flat_map(|y| g[(y * w) as usize..((y + 1) * w) as usize].to_vec()).collect();
    let plan = classify(w, h, &bottom_up, &PlanStyle::default());
    let options = SimOptions { waypoint_spacing: 1.0, clearance: 0.3, ..SimOptions::default() };
    let d = drive(&plan, &options).expect("drive");
    let mut log = Vec::new();
    carmen::write_log(&mut log, &d.scans, &d.true_poses, "a synthetic log").expect("format");
    let path = dir.join("tiny.log");
    std::fs::write(&path, log).expect("write log");
    path
}

/// The table rows of stdout: (first cell, all cells).
fn table_rows(stdout: &str) -> Vec<Vec<String>> {
    stdout
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| Benchmark"))
        .map(|l| l.trim_matches('|').split('|').map(|c| c.trim().to_owned()).collect())
        .collect()
}

/// Every run of the summary: the criteria add up as the paper defines them.
fn check_summary(dir: &Path, expected: &[String]) {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let runs = v["runs"].as_array().expect("runs");
    let names: Vec<&str> = runs.iter().map(|r| r["method"].as_str().expect("name")).collect();
    assert_eq!(names, expected.iter().map(|s| if s == "Baseline" { "BL" } else { s }).collect::<Vec<_>>());
    for r in runs {
        let m = &r["metrics"];
        let f = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k} undefined in {r}"));
        assert!(m["uncertain"].as_u64().expect("count") > 0, "{r}");
        assert!((f("cord") + f("wrod") + f("notd") - 1.0).abs() < 1e-9, "{r}");
        assert!((f("tp") + f("fp") + f("tn") + f("fn") - f("cord") - f("wrod")).abs() < 1e-9, "{r}");
        assert!(r["seconds"].as_f64().expect("seconds") >= 0.0);
    }
    for file in ["table.md", "sheet.png", "input.png", "truth.map"] {
        assert!(dir.join(file).is_file(), "{file} missing");
    }
}

fn check_rows(rows: &[Vec<String>], expected: &[String]) {
    let names: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(names, expected);
    for r in rows {
        assert_eq!(r.len(), 13, "{r:?}");
        let pct = |i: usize| r[i].trim_end_matches('%').parse::<f64>().unwrap_or_else(|_| panic!("{r:?}"));
        // Whole percentages: the three shares add up to 100 up to rounding.
        assert!((pct(1) + pct(2) + pct(3) - 100.0).abs() <= 1.5, "{r:?}");
    }
}

#[test]
fn bench_office_on_a_tiny_plan() {
    let dir = tempfile::tempdir().expect("tempdir");
    let plan = write_plan(dir.path());
    let out = dir.path().join("out");
    let o = gridlore(&[
        "bench",
        "office",
        "--plan",
        plan.to_str().expect("utf-8 path"),
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}\n{stdout}", String::from_utf8_lossy(&o.stderr));
    let mut expected = vec!["Baseline".to_owned()];
    for suffix in ["_a", "_b"] {
        expected.extend((1..=5).map(|i| format!("C{i}{suffix}")));
    }
    check_rows(&table_rows(&stdout), &expected);
    check_summary(&out, &expected);
    // The wall windows are the paper's shares of the width (140 cells): 12 % is 16.8 → 17, 2 % is 2.8 → 3.
    assert!(stdout.contains("- C1_a: wall_len 17 (12 % of 140), w_wall 10, w_empty 5"), "{stdout}");
    assert!(stdout.contains("- C5_b: wall_len 3 (2 % of 140), w_wall 5, w_empty 10"), "{stdout}");
    assert!(stdout.contains("inside the building"), "{stdout}");
}

#[test]
fn bench_intel_on_a_tiny_log() {
    let dir = tempfile::tempdir().expect("tempdir");
    let plan = write_plan(dir.path());
    let log = write_log(dir.path());
    let out = dir.path().join("out");
    let o = gridlore(&[
        "bench",
        "intel",
        "--log",
        log.to_str().expect("utf-8 path"),
        "--plan",
        plan.to_str().expect("utf-8 path"),
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}\n{stdout}", String::from_utf8_lossy(&o.stderr));
    let mut expected = vec!["Baseline".to_owned()];
    expected.extend((1..=5).map(|i| format!("C{i}")));
    check_rows(&table_rows(&stdout), &expected);
    check_summary(&out, &expected);
    // The plan the log was simulated in aligns onto its own map.
    let agreement: f64 = stdout
        .split("agrees with ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no agreement in {stdout}"));
    assert!(agreement > 90.0, "{stdout}");
}

#[test]
fn bench_office_reports_a_missing_plan_and_refuses_to_overwrite_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let o = gridlore(&["bench", "office", "--plan", dir.path().join("none.png").to_str().expect("utf-8 path")]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("none.png"));
    // A plan named like an output in the output folder is not overwritten.
    let plan = write_plan(dir.path());
    let input_png = dir.path().join("input.png");
    std::fs::rename(&plan, &input_png).expect("rename");
    let o = gridlore(&[
        "bench",
        "office",
        "--plan",
        input_png.to_str().expect("utf-8 path"),
        "--out",
        dir.path().to_str().expect("utf-8 path"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("refusing to overwrite"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
