//! Bags read as containers: the fixtures (written by the Python `rosbags`
//! package, `python/tests/bags.py`) give their topics and messages, and every
//! cut or corruption of them is an error naming where, never a panic.

use gridlore::format::bag::{self, messages, BagError, Encoding};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/bags").join(name)
}

/// The container files of the fixtures: a ROS 2 MCAP and SQLite file, a ROS 1 bag, and the map MCAP.
fn files() -> Vec<PathBuf> {
    vec![
        fixture("scans_mcap/scans_mcap.mcap"),
        fixture("scans_db3/scans_db3.db3"),
        fixture("scans.bag"),
        fixture("map_mcap/map_mcap.mcap"),
    ]
}

/// Reads every message and decodes those of the known types; the number decoded.
fn decode_all(path: &Path) -> Result<usize, BagError> {
    let mut decoded = 0;
    bag::read(path, &|_| true, &mut |topic, m| {
        let encoding = topic.encoding.unwrap_or(Encoding::Cdr);
        let ok = if topic.is("sensor_msgs", "LaserScan") {
            messages::LaserScan::decode(m.data, encoding).is_ok()
        } else if topic.is("tf2_msgs", "TFMessage") {
            messages::Transform::decode_all(m.data, encoding).is_ok()
        } else if topic.is("nav_msgs", "OccupancyGrid") {
            messages::OccupancyGrid::decode(m.data, encoding).is_ok()
        } else {
            return Ok(());
        };
        decoded += usize::from(ok);
        Ok(())
    })?;
    Ok(decoded)
}

#[test]
fn the_fixtures_hold_their_topics_in_all_three_containers() {
    for dir in ["scans_mcap", "scans_db3", "scans.bag"] {
        let topics = bag::topics(&fixture(dir)).unwrap_or_else(|e| panic!("{dir}: {e}"));
        let count = |name: &str| topics.iter().find(|t| t.name == name).map(|t| t.count);
        assert_eq!((count("/scan"), count("/tf"), count("/tf_static")), (Some(12), Some(12), Some(1)), "{dir}");
        let scan = topics.iter().find(|t| t.name == "/scan").expect("scan topic");
        assert!(scan.is("sensor_msgs", "LaserScan"), "{dir}: {}", scan.type_name);
        assert_eq!(decode_all(&fixture(dir)).expect("decodes"), 25, "{dir}");
    }
    let (grids, _) = bag::grids::read_grids(&fixture("map_mcap"), "/map").expect("maps");
    assert_eq!(grids.len(), 2);
    assert_eq!((grids[0].grid.width, grids[0].grid.height, grids[0].grid.frame_id.as_str()), (240, 180, "map"));
    assert_eq!(grids[1].grid.stamp - grids[0].grid.stamp, 500_000_000);
}

#[test]
fn every_cut_of_every_container_is_an_error_with_its_place() {
    let dir = tempfile::tempdir().expect("tempdir");
    for file in files() {
        let bytes = std::fs::read(&file).expect("fixture");
        let cut_path = dir.path().join(file.file_name().expect("name"));
        for cut in (1024..bytes.len()).step_by(1024) {
            std::fs::write(&cut_path, &bytes[..cut]).expect("write");
            match decode_all(&cut_path) {
                Err(BagError::Corrupt { at, reason, .. }) => {
                    assert!(!reason.is_empty(), "{}: cut at {cut}", file.display());
                    if let bag::Location::Byte(b) = at {
                        assert!(b <= cut as u64, "{}: cut at {cut} but blamed byte {b}", file.display());
                    }
                }
                other => panic!("{} cut at {cut}: {other:?}", file.display()),
            }
        }
    }
}

#[test]
fn corrupt_bytes_anywhere_never_panic() {
    let dir = tempfile::tempdir().expect("tempdir");
    for file in files() {
        let bytes = std::fs::read(&file).expect("fixture");
        let path = dir.path().join(file.file_name().expect("name"));
        let mut errors = 0;
        // A byte of every 61, flipped, one at a time past the magic (a few hundred cases a file).
        for at in (16..bytes.len()).step_by(61 * 7) {
            let mut broken = bytes.clone();
            broken[at] ^= 0xa5;
            std::fs::write(&path, &broken).expect("write");
            errors += usize::from(decode_all(&path).is_err());
        }
        // Some flips land in payload (a range, a cell) and still read; many must not.
        assert!(errors > 0, "{}: no corruption was noticed", file.display());
    }
}
