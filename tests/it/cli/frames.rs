//! Maps keep their place in the world: the resolution and origin of a ROS
//! map (or of `map-log`, or given with `--resolution`/`--origin`) come back
//! in every map written from it, in ROS YAML and in a `.npy`'s sidecar.

use crate::support::cli::gridlore;
use std::path::Path;

fn ok(args: &[&str]) -> String {
    let o = gridlore(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// A map_server map as TurtleBot3's, 5 × 3 cells: origin (-10, -10), 5 cm cells.
fn turtlebot_style(dir: &Path) -> std::path::PathBuf {
    let yaml = dir.join("tb3.yaml");
    // P5, rows top-down: free, occupied and unknown pixels.
    let mut pgm = b"P5\n5 3\n255\n".to_vec();
    pgm.extend_from_slice(&[254, 254, 0, 254, 254, 254, 205, 0, 205, 254, 254, 254, 0, 254, 254]);
    std::fs::write(dir.join("tb3.pgm"), pgm).expect("pgm");
    std::fs::write(
        &yaml,
        "image: tb3.pgm\nresolution: 0.050000\norigin: [-10.000000, -10.000000, 0.000000]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .expect("yaml");
    yaml
}

/// The resolution and origin a map YAML states.
fn frame_in(yaml: &Path) -> (f64, Vec<f64>) {
    let text = std::fs::read_to_string(yaml).expect("yaml");
    let value = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("no {key} in {text}"))
            .trim()
            .to_string()
    };
    let resolution = value("resolution:").parse().expect("number");
    let origin =
        value("origin:").trim_matches(['[', ']']).split(',').map(|v| v.trim().parse().expect("number")).collect();
    (resolution, origin)
}

/// The frame `info --json` reports.
fn info_frame(map: &Path) -> serde_json::Value {
    let o = gridlore(&["info", s(map), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    v["frame"].clone()
}

#[test]
fn a_ros_map_keeps_its_frame_through_every_command() {
    let d = tempfile::tempdir().expect("tempdir");
    let tb3 = turtlebot_style(d.path());
    let expected = (0.05, vec![-10.0, -10.0, 0.0]);
    let out = d.path().join("converted.yaml");
    ok(&["convert", s(&tb3), "-o", s(&out)]);
    assert_eq!(frame_in(&out), expected, "convert");
    let solved = d.path().join("solved.yaml");
    ok(&["solve", s(&tb3), "-o", s(&solved)]);
    assert_eq!(frame_in(&solved), expected, "solve");
    let filtered = d.path().join("filtered.yaml");
    ok(&["baseline", s(&tb3), "-o", s(&filtered)]);
    assert_eq!(frame_in(&filtered), expected, "baseline");
    // Through a mass map and back: the frame rides in the sidecar.
    let npy = d.path().join("tb3.npy");
    ok(&["convert", s(&tb3), "-o", s(&npy)]);
    assert!(d.path().join("tb3.frame.json").exists(), "the sidecar is written");
    assert_eq!(info_frame(&npy), serde_json::json!({"resolution": 0.05, "origin": [-10.0, -10.0, 0.0]}));
    let fused = d.path().join("fused.npy");
    ok(&["fuse", s(&npy), s(&npy), "-o", s(&fused)]);
    let back = d.path().join("back.yaml");
    ok(&["categorize", s(&fused), "-o", s(&back)]);
    assert_eq!(frame_in(&back), expected, "fuse, then categorize");
    // The same cells come back, too.
    let (a, b) = (d.path().join("a.map"), d.path().join("b.map"));
    ok(&["convert", s(&tb3), "-o", s(&a)]);
    ok(&["convert", s(&back), "-o", s(&b)]);
    assert_eq!(std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"));
}

#[test]
fn flags_set_the_frame_and_maps_without_one_get_the_default() {
    let d = tempfile::tempdir().expect("tempdir");
    let tb3 = turtlebot_style(d.path());
    let moved = d.path().join("moved.yaml");
    ok(&["convert", s(&tb3), "-o", s(&moved), "--origin", "-1.5,2.25,0.5", "--resolution", "0.1"]);
    assert_eq!(frame_in(&moved), (0.1, vec![-1.5, 2.25, 0.5]));
    let only_origin = d.path().join("only_origin.yaml");
    ok(&["convert", s(&tb3), "-o", s(&only_origin), "--origin=3,4"]);
    assert_eq!(frame_in(&only_origin), (0.05, vec![3.0, 4.0, 0.0]), "the input's resolution stays");
    // A text map has no frame: the YAML gets 5 cm cells at the world origin, a .npy no sidecar.
    let text = d.path().join("plain.map");
    ok(&["convert", s(&tb3), "-o", s(&text)]);
    let plain = d.path().join("plain.yaml");
    ok(&["convert", s(&text), "-o", s(&plain)]);
    assert_eq!(frame_in(&plain), (0.05, vec![0.0, 0.0, 0.0]));
    let npy = d.path().join("plain.npy");
    ok(&["convert", s(&text), "-o", s(&npy)]);
    assert!(!d.path().join("plain.frame.json").exists());
    assert_eq!(info_frame(&npy), serde_json::Value::Null);
    for bad in [["--resolution", "0"], ["--resolution", "nan"], ["--origin", "1,2,3,4"], ["--origin", "inf,0"]] {
        let out = d.path().join("bad.yaml");
        let o = gridlore(&["convert", s(&tb3), "-o", s(&out), bad[0], bad[1]]);
        assert_eq!(o.status.code(), Some(if bad[0] == "--origin" { 2 } else { 1 }), "{bad:?}");
        assert!(!out.exists(), "{bad:?} wrote a map");
    }
}

#[test]
fn map_log_writes_the_origin_it_prints() {
    let d = tempfile::tempdir().expect("tempdir");
    let log = d.path().join("two.log");
    let ranges = vec!["2.0"; 181].join(" ");
    std::fs::write(
        &log,
        format!(
            "FLASER 181 {ranges} 5.0 7.0 0.0 5.0 7.0 0.0 1.0 host 1.0\nFLASER 181 {ranges} 5.5 7.0 0.0 5.5 7.0 0.0 2.0 host 2.0\n"
        ),
    )
    .expect("log");
    let yaml = d.path().join("two.yaml");
    let said = ok(&["map-log", s(&log), "-o", s(&yaml), "--resolution", "0.1"]);
    let (resolution, origin) = frame_in(&yaml);
    assert_eq!(resolution, 0.1);
    let printed = format!("origin ({:.3}, {:.3})", origin[0], origin[1]);
    assert!(said.contains(&printed), "printed `{said}`, wrote {origin:?}");
    assert!(origin[0] < 5.0 && origin[1] < 7.0 && origin[0] > 2.0, "{origin:?}");
}

#[test]
fn maps_in_different_frames_are_not_fused_and_stale_sidecars_are_caught() {
    let d = tempfile::tempdir().expect("tempdir");
    let tb3 = turtlebot_style(d.path());
    let (a, b) = (d.path().join("a.npy"), d.path().join("b.npy"));
    ok(&["convert", s(&tb3), "-o", s(&a)]);
    ok(&["convert", s(&tb3), "-o", s(&b), "--origin", "0,0"]);
    let fused = d.path().join("fused.npy");
    let o = gridlore(&["fuse", s(&a), s(&b), "-o", s(&fused)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different frames"), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!fused.exists());
    // A map without a frame written over one with a frame takes its sidecar away, whole or
    // tile by tile: same size, the old frame would be the new map's.
    let text = d.path().join("plain.map");
    ok(&["convert", s(&tb3), "-o", s(&text)]);
    for job in [vec!["convert", s(&text), "-o", s(&a)], vec!["solve", s(&text), "--tile", "2", "-o", s(&a)]] {
        ok(&["convert", s(&tb3), "-o", s(&a)]);
        assert!(d.path().join("a.frame.json").exists(), "{job:?}");
        ok(&job);
        assert!(!d.path().join("a.frame.json").exists(), "{job:?} left the old sidecar");
        assert_eq!(info_frame(&a), serde_json::Value::Null, "{job:?}");
    }
    ok(&["convert", s(&tb3), "-o", s(&a)]);
    // A sidecar left beside another map of another size.
    let other = d.path().join("other.npy");
    ok(&["convert", s(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/office.map")), "-o", s(&other)]);
    std::fs::copy(d.path().join("a.frame.json"), d.path().join("other.frame.json")).expect("copy");
    let o = gridlore(&["info", s(&other)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("is the frame of a 5 × 3 map"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
