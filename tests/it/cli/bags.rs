//! Bags in, bags out: `map-log` from the scans of a bag equals `map-log` from
//! the CARMEN log they were made from (`python/tests/bags.py` wrote them with
//! `rosbags`), `solve --topic` derives a bag's OccupancyGrid messages into an
//! MCAP bag with the same stamps and frame, and bad bags fail with their place.

use crate::support::cli::{flat_text, gridlore};
use gridlore::format::bag::grids::read_grids;
use gridlore::format::{read_map, AnyMap};
use gridlore::map::State;
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/bags").join(name)
}

fn ok(args: &[&str]) -> String {
    let o = gridlore(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The first `scans` FLASER lines of the Freiburg log, as the fixtures hold them.
fn short_log(dir: &Path, scans: usize) -> PathBuf {
    let gz = std::fs::File::open(concat!(env!("CARGO_MANIFEST_DIR"), "/data/logs/freiburg-101-corrected.log.gz"))
        .expect("log");
    let mut text = String::new();
    std::io::Read::read_to_string(&mut flate2::read::GzDecoder::new(gz), &mut text).expect("gzip");
    let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("FLASER")).take(scans).collect();
    let path = dir.join("short.log");
    std::fs::write(&path, lines.join("\n") + "\n").expect("write log");
    path
}

fn masses(path: &Path) -> Vec<[f64; 4]> {
    match read_map(path).expect("mass map") {
        AnyMap::Mass(m) => m.cells().iter().map(|c| c.0).collect(),
        AnyMap::Categorical(_) => panic!("{}: not a mass map", path.display()),
    }
}

fn origin(npy: &Path) -> Vec<f64> {
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(npy.with_extension("frame.json")).expect("sidecar"))
            .expect("JSON");
    json["origin"].as_array().expect("origin").iter().map(|v| v.as_f64().expect("number")).collect()
}

#[test]
fn map_log_from_each_container_equals_map_log_from_the_carmen_log() {
    let d = tempfile::tempdir().expect("tempdir");
    let reference = d.path().join("carmen.npy");
    ok(&["map-log", s(&short_log(d.path(), 12)), "-o", s(&reference)]);
    let want = masses(&reference);
    assert!(want.iter().any(|m| m[2] > 0.5), "the log maps some obstacles");
    for bag in ["scans_mcap", "scans_db3", "scans.bag", "scans_mcap/scans_mcap.mcap"] {
        let out = d.path().join(format!("{}.npy", bag.replace('/', "_")));
        ok(&["map-log", s(&fixture(bag)), "--scan", "/scan", "--frame", "map", "-o", s(&out)]);
        let got = masses(&out);
        assert_eq!(got.len(), want.len(), "{bag}: grid size");
        let worst =
            got.iter().zip(&want).flat_map(|(a, b)| (0..4).map(move |k| (a[k] - b[k]).abs())).fold(0.0, f64::max);
        assert!(worst <= 1e-6, "{bag}: masses differ by {worst}");
        let (a, b) = (origin(&out), origin(&reference));
        assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9), "{bag}: origin {a:?} against {b:?}");
    }
}

#[test]
fn map_log_in_another_frame_and_without_transforms() {
    let d = tempfile::tempdir().expect("tempdir");
    // In `base_link` every scan is taken from the same pose (the static offset): another map than in `map`.
    let (in_map, in_base) = (d.path().join("map.npy"), d.path().join("base.npy"));
    ok(&["map-log", s(&fixture("scans_mcap")), "-o", s(&in_map)]);
    ok(&["map-log", s(&fixture("scans_mcap")), "--frame", "base_link", "-o", s(&in_base)]);
    assert!(masses(&in_map) != masses(&in_base), "the frame made no difference");
    // No TF topic: every scan lacks a pose, and the error says why.
    let o = gridlore(&["map-log", s(&fixture("scans.bag")), "--tf", "/nothing", "-o", s(&in_map)]);
    assert!(!o.status.success());
    let text = flat_text(&o);
    assert!(text.contains("noneofthe12scans") && text.contains("scan1:"), "{text}");
    let o = gridlore(&["map-log", s(&fixture("scans.bag")), "--scan", "/laser", "-o", s(&in_map)]);
    assert!(!o.status.success());
    let text = flat_text(&o);
    assert!(text.contains("hasnotopic`/laser`") && text.contains("/scan(sensor_msgs/LaserScan)"), "{text}");
}

#[test]
fn replay_of_a_bag_equals_replay_of_its_log() {
    let d = tempfile::tempdir().expect("tempdir");
    let log = short_log(d.path(), 12);
    let (a, b) = (d.path().join("log"), d.path().join("bag"));
    ok(&["replay", s(&log), "--every", "5", "--format", "map", "-o", s(&a)]);
    ok(&["replay", s(&fixture("scans_db3")), "--every", "5", "--format", "map", "-o", s(&b)]);
    for frame in ["frame_000005.map", "frame_000010.map", "frame_000012.map"] {
        let (x, y) =
            (std::fs::read(a.join(frame)).expect("log frame"), std::fs::read(b.join(frame)).expect("bag frame"));
        assert_eq!(x, y, "{frame}");
    }
}

/// The ROS value of a derived state, as `solve -o X.mcap` writes it.
fn ros_value(s: State) -> i8 {
    match s {
        State::Empty => 0,
        State::Occupied => 100,
        State::Unknown | State::Conflict => -1,
    }
}

fn derived_values(path: &Path) -> Vec<i8> {
    read_map(path).expect("derived map").into_categorical().cells().iter().map(|&s| ros_value(s)).collect()
}

#[test]
fn solve_derives_each_map_of_a_bag_into_a_bag_with_its_stamps_and_frame() {
    let d = tempfile::tempdir().expect("tempdir");
    let out = d.path().join("derived.mcap");
    let text = ok(&["solve", s(&fixture("map_mcap")), "--topic", "/map", "-o", s(&out)]);
    assert!(text.contains("derived whole") && text.contains("updated"), "{text}");
    let (input, _) = read_grids(&fixture("map_mcap"), "/map").expect("input maps");
    let (derived, topics) = read_grids(&out, "/map_derived").expect("derived maps");
    assert_eq!(topics.len(), 1);
    assert_eq!(derived.len(), 2);
    // The first message is the YAML map the fixture was made from: the same cells as `solve` on it.
    let yaml_derived = d.path().join("yaml.map");
    ok(&["solve", "examples/ros/office_scale.yaml", "-o", s(&yaml_derived)]);
    assert_eq!(derived[0].grid.data, derived_values(&yaml_derived));
    assert_ne!(derived[0].grid.data, input[0].grid.data, "the rules changed cells");
    // The second, updated by the live session, is what deriving it whole gives.
    let second = d.path().join("second.map");
    ok(&["solve", s(&fixture("map_mcap")), "--at", "1700000000.5", "-o", s(&second)]);
    assert_eq!(derived[1].grid.data, derived_values(&second));
    assert_ne!(derived[0].grid.data, derived[1].grid.data);
    for (a, b) in input.iter().zip(&derived) {
        assert_eq!((a.log_time, a.grid.stamp, &a.grid.frame_id), (b.log_time, b.grid.stamp, &b.grid.frame_id));
        assert_eq!(
            (a.grid.resolution, a.grid.width, a.grid.position),
            (b.grid.resolution, b.grid.width, b.grid.position)
        );
    }
    // The same input gives the same bytes.
    let again = d.path().join("again.mcap");
    ok(&["solve", s(&fixture("map_mcap")), "-o", s(&again)]);
    assert_eq!(std::fs::read(&out).expect("first"), std::fs::read(&again).expect("second"));
    // With the masses beside the maps, as Foxglove grids: a second topic, one grid a map.
    let with_masses = d.path().join("masses.mcap");
    ok(&["solve", s(&fixture("map_mcap")), "-o", s(&with_masses), "--masses-topic", "/map_masses"]);
    let topics = gridlore::format::bag::topics(&with_masses).expect("bag");
    let listed: Vec<(&str, &str, u64)> =
        topics.iter().map(|t| (t.name.as_str(), t.type_name.as_str(), t.count)).collect();
    assert_eq!(
        listed,
        [("/map_derived", "nav_msgs/msg/OccupancyGrid", 2), ("/map_masses", "foxglove_msgs/msg/Grid", 2)]
    );
    // `--every 2` keeps the first and the last.
    let json = ok(&["solve", s(&fixture("map_mcap")), "--every", "5", "--json"]);
    let json: serde_json::Value = serde_json::from_str(&json).expect("JSON");
    let picked: Vec<u64> =
        json["messages"].as_array().expect("list").iter().map(|m| m["index"].as_u64().expect("n")).collect();
    assert_eq!(picked, [1, 2]);
}

#[test]
fn solve_on_a_bag_refuses_what_it_cannot_do() {
    let d = tempfile::tempdir().expect("tempdir");
    let yaml = d.path().join("one.yaml");
    let cases: [(&[&str], &str); 4] = [
        (&["--topic", "/map", "-o", s(&yaml)], "holdsonemapandtopic`/map`has2messages"),
        (&["--topic", "/chatter"], "carries`std_msgs/msg/String`,notnav_msgs/OccupancyGrid"),
        (&["--topic", "/maps"], "hasnotopic`/maps`"),
        (&["--at", "5"], "nomessageonthetopicisstampedatorbefore5s"),
    ];
    for (extra, want) in cases {
        let o = gridlore(&[&["solve", s(&fixture("map_mcap"))][..], extra].concat());
        assert!(!o.status.success(), "{extra:?}");
        assert!(flat_text(&o).contains(want), "{extra:?}: {}", flat_text(&o));
    }
    assert!(!yaml.exists());
    let o = gridlore(&["solve", "examples/office.map", "--topic", "/map"]);
    assert!(!o.status.success() && flat_text(&o).contains("isnotone"), "{}", flat_text(&o));
}

#[test]
fn info_lists_a_bags_topics_and_a_cut_bag_is_an_error_naming_the_byte() {
    let text = ok(&["info", s(&fixture("scans.bag"))]);
    assert!(text.contains("3 topics, 25 messages"), "{text}");
    assert!(text.contains("/scan") && text.contains("sensor_msgs/LaserScan") && text.contains("31.452 s"), "{text}");
    let json: serde_json::Value =
        serde_json::from_str(&ok(&["info", s(&fixture("map_mcap")), "--json"])).expect("JSON");
    assert_eq!(json["topics"][0]["name"], "/map");
    assert_eq!(json["topics"][0]["count"], 2);
    assert_eq!(json["start"], 1_700_000_000.0);
    let d = tempfile::tempdir().expect("tempdir");
    let bytes = std::fs::read(fixture("map_mcap/map_mcap.mcap")).expect("fixture");
    let cut = d.path().join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).expect("write");
    for args in [&["info", s(&cut)][..], &["solve", s(&cut), "-o", s(&d.path().join("x.mcap"))]] {
        let o = gridlore(args);
        let text = flat_text(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {text}");
        assert!(text.contains("isacorruptortruncatedMCAPfile") && text.contains("atbyte"), "{text}");
    }
}

#[test]
fn bench_reveal_reads_a_bag_as_the_carmen_log_it_was_made_from() {
    let d = tempfile::tempdir().expect("tempdir");
    let log = short_log(d.path(), 12);
    let reveal = |input: &Path| -> serde_json::Value {
        let out = ok(&["bench", "reveal", s(input), "--keep", "1/2", "--rules", "rules/scans.rules", "--json"]);
        let mut v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
        // The logs' names and the seconds differ; every figure must not.
        strip(&mut v);
        v
    };
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| !k.contains("seconds") && k != "log" && k != "name" && k != "path");
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let want = reveal(&log);
    assert_eq!(reveal(&fixture("scans.bag")), want);
    assert_eq!(reveal(&fixture("scans_mcap")), want);
}
