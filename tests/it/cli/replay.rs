//! `gridlore replay`: the frames of a live replay of a log equal `map-log
//! --first N` (the same grid, the first N scans) followed by `solve`, the
//! summary counts the updates, and bad arguments fail cleanly.

use crate::support::cli::gridlore;
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

fn ok(args: &[&str]) -> String {
    let o = gridlore(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The first `scans` FLASER lines of the Intel log (the other lines dropped).
fn short_log(dir: &Path, scans: usize) -> PathBuf {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/logs/intel.gfs.log")).expect("log");
    let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("FLASER")).take(scans).collect();
    let path = dir.join("short.log");
    std::fs::write(&path, lines.join("\n") + "\n").expect("write log");
    path
}

#[test]
fn replay_frames_equal_map_log_and_solve_on_each_prefix() {
    let d = tempfile::tempdir().expect("tempdir");
    let log = short_log(d.path(), 45);
    let frames = d.path().join("frames");
    // A short wall window, so that the rules change many cells of these small maps.
    let set = ["--set", "wall_len=3"];
    let out =
        ok(&[&["replay", s(&log), "--every", "10", "-o", s(&frames), "--format", "map", "--json"][..], &set].concat());
    let json: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let steps: Vec<u64> =
        json["updates"].as_array().expect("updates").iter().map(|u| u["scans"].as_u64().expect("n")).collect();
    assert_eq!(steps, [10, 20, 30, 40, 45]);
    assert_eq!(json["latency_seconds"]["count"], 5);
    assert!(json["log_seconds"].as_f64().expect("timestamps") > 0.0);
    let mut changed_somewhere = false;
    for n in [10u64, 30, 45] {
        let frame = frames.join(format!("frame_{n:06}.map"));
        let mass = d.path().join(format!("prefix_{n}.npy"));
        let derived = d.path().join(format!("derived_{n}.map"));
        ok(&["map-log", s(&log), "--first", &n.to_string(), "-o", s(&mass)]);
        ok(&[&["solve", s(&mass), "-o", s(&derived)][..], &set].concat());
        let (a, b) =
            (std::fs::read_to_string(&frame).expect("frame"), std::fs::read_to_string(&derived).expect("solve"));
        assert_eq!(a, b, "frame after {n} scans");
        let fused = d.path().join(format!("fused_{n}.map"));
        ok(&["convert", s(&mass), "-o", s(&fused)]);
        changed_somewhere |= std::fs::read_to_string(&fused).expect("fused") != a;
    }
    assert!(changed_somewhere, "the rules changed no cell: the comparison proves little");
    // Every update's frame is there, and nothing else.
    let mut names: Vec<String> = std::fs::read_dir(&frames)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into())
        .collect();
    names.sort();
    assert_eq!(names.len(), 5, "{names:?}");

    // --last: only the final frame; the summary in words.
    let last = d.path().join("last");
    let text = ok(&[&["replay", s(&log), "--every", "20", "-o", s(&last), "--last"][..], &set].concat());
    assert!(text.contains("3 updates") && text.contains("median") && text.contains("p95"), "{text}");
    let names: Vec<_> = std::fs::read_dir(&last).expect("dir").map(|e| e.expect("entry").file_name()).collect();
    assert_eq!(names, [std::ffi::OsString::from("frame_000045.png")]);
}

#[test]
fn replay_refuses_bad_arguments() {
    let d = tempfile::tempdir().expect("tempdir");
    let o = gridlore(&["replay", "data/logs/intel.gfs.log", "--every", "0", "-o", s(d.path())]);
    assert_eq!(o.status.code(), Some(2), "--every 0 is a usage error");
    let o = gridlore(&["replay", s(&d.path().join("absent.log")), "-o", s(d.path())]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("absent.log"));
    let log = short_log(d.path(), 5);
    let o = gridlore(&["replay", s(&log), "-o", s(d.path()), "--resolution=-1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
}
