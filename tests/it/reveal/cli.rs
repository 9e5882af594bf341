//! `gridlore bench reveal` on a tiny log: its files, its JSON, the same bytes whatever the threads.

use super::grid::corridor;
use crate::support::cli::{arg, gridlore, succeed};

fn tiny_log(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("corridor.log");
    let mut text = Vec::new();
    gridlore::mapping::carmen::write_log(&mut text, &corridor(16), &[], "test").unwrap();
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn bench_reveal_writes_its_report_pictures_and_json_the_same_on_any_threads() {
    let dir = tempfile::tempdir().unwrap();
    let log = tiny_log(dir.path());
    let run = |threads: &str, out: &str| {
        let out_dir = dir.path().join(out);
        let o = succeed(&[
            "bench",
            "reveal",
            &arg(&log),
            "--keep",
            "1/4",
            "--resolution",
            "0.1",
            "--threads",
            threads,
            "--json",
            "-o",
            &arg(&out_dir),
        ]);
        (o, out_dir)
    };
    let (one, a) = run("1", "a");
    let (_, b) = run("2", "b");
    for file in ["report.md", "reveal.json", "corridor/errors-scans.png", "corridor/thinned.npy"] {
        let (x, y) = (std::fs::read(a.join(file)).unwrap(), std::fs::read(b.join(file)).unwrap());
        assert!(x == y, "{file} differs between 1 and 2 threads");
    }
    let json: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
    let methods = json["logs"][0]["methods"].as_array().unwrap();
    let names: Vec<&str> = methods.iter().map(|m| m["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["baseline", "larger-mass", "office", "office-evidence", "scans"]);
    for m in methods {
        let all = &m["all"];
        let (revealed, decided, right) =
            (all["revealed"].as_u64().unwrap(), all["decided"].as_u64().unwrap(), all["right"].as_u64().unwrap());
        assert!(right <= decided && decided <= revealed, "{m}");
        let parts: u64 = ["lean", "vacuous", "conflict"].iter().map(|c| m[c]["revealed"].as_u64().unwrap()).sum();
        assert_eq!(parts, revealed);
    }
    // Keeping every 4th scan of a drive leaves cells for the rest to reveal.
    assert!(methods[0]["all"]["revealed"].as_u64().unwrap() > 0);
    assert_eq!(methods[1]["vacuous"]["decided"], 0, "the larger-mass filter never decides a vacuous cell");
    // `baseline --larger-mass` on the thinned map written is the filter bench reveal scored.
    let thinned = a.join("corridor/thinned.npy");
    let filtered = dir.path().join("filtered.map");
    succeed(&["baseline", "--larger-mass", &arg(&thinned), "-o", &arg(&filtered)]);
    let masses = gridlore::format::read_mass(&thinned).unwrap();
    let got = gridlore::format::read_map(&filtered).unwrap().into_categorical();
    assert_eq!(got, gridlore::eval::larger_mass::larger_mass(&masses));
    assert!(got.cells().iter().zip(masses.cells()).any(|(s, m)| s.is_fixed() && !m.categorize().is_fixed()));
    let report = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(report.contains("| corridor |"), "{report}");
}

#[test]
fn bench_reveal_refuses_two_thinnings_and_a_bad_fraction() {
    let two = gridlore(&["bench", "reveal", "x.log", "--keep", "1/4", "--first", "0.5"]);
    assert_eq!(two.status.code(), Some(2));
    let bad = gridlore(&["bench", "reveal", "x.log", "--keep", "1/0"]);
    assert!(String::from_utf8_lossy(&bad.stderr).contains("1/K"), "{}", String::from_utf8_lossy(&bad.stderr));
    let missing = gridlore(&["bench", "reveal", "no-such.log"]);
    assert_eq!(missing.status.code(), Some(1));
}
