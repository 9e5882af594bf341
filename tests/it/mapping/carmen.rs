//! The CARMEN log reader on tiny logs written into a temporary folder.

use gridlore::mapping::carmen::{open_log, read_log, read_scans, CarmenError, LineError};
use std::f64::consts::PI;
use std::io::Write;

fn flaser(ranges: &[f64], pose: (f64, f64, f64)) -> String {
    let r: Vec<String> = ranges.iter().map(|r| format!("{r}")).collect();
    format!(
        "FLASER {} {} {} {} {} {} {} {} 12.5 host 12.5\n",
        ranges.len(),
        r.join(" "),
        pose.0,
        pose.1,
        pose.2,
        pose.0,
        pose.1,
        pose.2
    )
}

#[test]
fn reads_flaser_lines_and_skips_the_rest() {
    let log = format!(
        "# a comment\nODOM 0 0 0 0 0 0 0.1 host 0.1\n{}NEFF 12.3\n{}",
        flaser(&vec![1.5; 180], (1.0, 2.0, 0.5)),
        flaser(&vec![2.0; 361], (-1.0, 0.0, 0.0)),
    );
    let scans = read_scans(log.as_bytes(), "mem.log").expect("parses");
    assert_eq!(scans.len(), 2);
    let s = &scans[0];
    assert_eq!(s.ranges.len(), 180);
    assert_eq!((s.pose.x, s.pose.y, s.pose.theta), (1.0, 2.0, 0.5));
    assert_eq!(s.timestamp, 12.5);
    // 180 beams: 1° steps from −90°, the last at +89°.
    assert!((s.start_angle + PI / 2.0).abs() < 1e-12);
    assert!((s.angle_step - PI / 180.0).abs() < 1e-12);
    assert!((s.beam_angle(90) - 0.5).abs() < 1e-12);
    // 361 beams: 0.5° steps covering −90°..+90° inclusive.
    let t = &scans[1];
    assert!((t.angle_step - PI / 360.0).abs() < 1e-12);
    assert!((t.beam_angle(360) - PI / 2.0).abs() < 1e-12);
}

#[test]
fn gzip_logs_are_read_like_plain_ones() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = format!("{}{}", flaser(&[1.0, 2.0, 3.0], (0.0, 0.0, 0.0)), flaser(&[4.0; 181], (1.0, 1.0, 1.0)));
    let plain = dir.path().join("room.log");
    std::fs::write(&plain, &text).expect("write");
    let gz = dir.path().join("room.log.gz");
    let mut enc =
        flate2::write::GzEncoder::new(std::fs::File::create(&gz).expect("create"), flate2::Compression::fast());
    enc.write_all(text.as_bytes()).expect("compress");
    enc.finish().expect("finish");
    let a = read_log(&plain).expect("plain");
    let b = read_log(&gz).expect("gzip");
    assert_eq!(a.len(), 2);
    assert_eq!(a, b);
}

#[test]
fn bad_lines_name_the_file_and_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("bad.log");
    let cases: [(&str, LineError); 3] = [
        ("FLASER 3 1.0 2.0 x 0 0 0 0 0 0 1 h 1\n", LineError::BadNumber { field: "r_3".into(), text: "x".into() }),
        ("FLASER 3 1.0 2.0 3.0 0 0\n", LineError::MissingField("theta".into())),
        ("FLASER -2 1 2\n", LineError::BadBeamCount("-2".into())),
    ];
    for (line, expected) in cases {
        std::fs::write(&path, format!("ODOM 0 0 0 0 0 0 0 h 0\n{}{line}", flaser(&[1.0], (0.0, 0.0, 0.0))))
            .expect("write");
        let err = read_log(&path).expect_err("must fail");
        match &err {
            CarmenError::BadLine { path: p, line, reason } => {
                assert_eq!(p, &path);
                assert_eq!(*line, 3);
                assert_eq!(reason, &expected);
            }
            other => panic!("unexpected error {other:?}"),
        }
        assert!(err.to_string().contains("line 3"), "{err}");
    }
    // A missing file is an I/O error, not a panic.
    assert!(matches!(open_log(&dir.path().join("none.log")), Err(CarmenError::Io { .. })));
}
