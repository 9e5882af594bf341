//! `gridlore simulate` end to end on a tiny floor plan, and its CARMEN log
//! read back by `gridlore map-log`.

use crate::support;
use crate::support::cli::gridlore;
use std::path::Path;

fn text_map(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path).expect("map").lines().filter(|l| !l.starts_with(';')).map(str::to_owned).collect()
}

#[test]
fn simulate_writes_maps_and_a_log_that_map_log_reads() {
    let dir = tempfile::tempdir().expect("tempdir");
    let plan = support::write_room_plan(dir.path(), 100, 80, 10);
    let out = dir.path().join("sim");
    let (plan_s, out_s) = (plan.to_string_lossy().into_owned(), out.to_string_lossy().into_owned());
    let args =
        ["simulate", "--plan", &plan_s, "-o", &out_s, "--log", "--waypoint-spacing", "1.0", "--clearance", "0.3"];
    let run = gridlore(&args);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    for f in ["input.npy", "input.map", "truth.map", "input.png", "input_mass.png", "truth.png", "scans.log"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let log = std::fs::read_to_string(out.join("scans.log")).expect("log");
    let flaser = log.lines().filter(|l| l.starts_with("FLASER 181 ")).count();
    assert!(flaser > 10, "{flaser} scans");
    assert_eq!(log.lines().filter(|l| l.starts_with("TRUEPOS ")).count(), flaser);

    // The same seed gives the same log, byte for byte.
    let again = gridlore(&args);
    assert!(again.status.success());
    assert_eq!(std::fs::read_to_string(out.join("scans.log")).expect("log"), log);

    // map-log maps the room from the log: free space inside, walls around it.
    let mapped = dir.path().join("mapped.map");
    let m = gridlore(&["map-log", &out.join("scans.log").to_string_lossy(), "-o", &mapped.to_string_lossy()]);
    assert!(m.status.success(), "{}", String::from_utf8_lossy(&m.stderr));
    let rows = text_map(&mapped);
    let count = |c: char| rows.iter().map(|r| r.chars().filter(|&x| x == c).count()).sum::<usize>();
    let (free, walls, cells) = (count('.'), count('#'), rows.iter().map(String::len).sum::<usize>());
    // The room's inside is 3.8 m × 2.8 m of a map sized to the hits plus a margin.
    assert!(free as f64 > 0.6 * cells as f64, "{free} free of {cells}");
    assert!(walls > 100, "{walls} wall cells");
    // An output format it cannot write fails before any work, naming the file.
    let bad = dir.path().join("mapped.txt");
    let b = gridlore(&["map-log", &out.join("scans.log").to_string_lossy(), "-o", &bad.to_string_lossy()]);
    assert_eq!(b.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&b.stderr).contains("mapped.txt"));
    assert!(!bad.exists());

    // The simulated input map agrees: mostly free where map-log found free space.
    let input = text_map(&out.join("input.map"));
    let input_free = input.iter().map(|r| r.chars().filter(|&x| x == '.').count()).sum::<usize>();
    assert!((free as f64 - input_free as f64).abs() < 0.1 * input_free as f64, "{free} vs {input_free}");

    // align writes the truth and its picture; a `.png` truth is its own picture.
    let input_map = out.join("input.map");
    let aligned = dir.path().join("aligned");
    std::fs::create_dir(&aligned).expect("mkdir");
    for (output, files) in [("t.map", &["t.map", "t.png"][..]), ("u.png", &["u.png"][..])] {
        let a = gridlore(&[
            "align",
            "--plan",
            &plan_s,
            "--map",
            &input_map.to_string_lossy(),
            "-o",
            &aligned.join(output).to_string_lossy(),
        ]);
        assert!(a.status.success(), "align -o {output}: {}", String::from_utf8_lossy(&a.stderr));
        for f in files {
            assert!(aligned.join(f).is_file(), "align -o {output}: {f} missing");
        }
    }
    assert_eq!(std::fs::read_dir(&aligned).expect("dir").count(), 3, "no other file written");
}
