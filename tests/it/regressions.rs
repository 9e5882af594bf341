//! Inputs that once crashed or blew up a reader (found by the fuzzers in
//! `fuzz/` or by review), kept so they never do again. Each folder under
//! `tests/regressions/` is fed the way the fuzz target of the same name feeds
//! its input; a case passes when it returns (error or not) without a panic.

use std::path::Path;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/regressions");

fn rules(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let mut parts = text.split('\0');
    let source = parts.next().unwrap_or_default();
    let overrides: Vec<(String, String)> =
        parts.filter_map(|p| p.split_once('=')).map(|(n, v)| (n.trim().to_string(), v.trim().to_string())).collect();
    let _ = gridlore::check::analyse(source, &[]);
    if let Err(report) = gridlore::check::load("case.rules", source, &overrides) {
        let _ = format!("{report:?}");
    }
}

fn read_as(data: &[u8], extension: &str) {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join(format!("case.{extension}"));
    std::fs::write(&path, data).expect("write case");
    let _ = gridlore::format::read_map(&path);
}

fn text_map(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Err(e) = gridlore::format::parse_text_map(text) {
            let _ = format!("{:?}", miette::Report::new(e));
        }
    }
    read_as(data, "map");
}

/// Two bytes (little-endian) of YAML length, the YAML, then the image named `map.pgm` (or `map.png`).
fn ros(data: &[u8]) {
    let _ = gridlore::format::pgm::decode(data);
    let Some((len, rest)) = data.split_first_chunk::<2>() else { return };
    let len = (u16::from_le_bytes(*len) as usize).min(rest.len());
    let (yaml, image) = rest.split_at(len);
    let dir = tempfile::tempdir().expect("tempdir");
    let image_name = if yaml.windows(4).any(|w| w == b".png") { "map.png" } else { "map.pgm" };
    std::fs::write(dir.path().join(image_name), image).expect("image");
    let path = dir.path().join("map.yaml");
    std::fs::write(&path, yaml).expect("yaml");
    let _ = gridlore::format::read_map(&path);
}

/// A CARMEN log, read as bytes and as a file (gzip by its magic), then the grid sized from it.
fn carmen(data: &[u8]) {
    use gridlore::mapping::carmen::{open_log, read_scans};
    use gridlore::mapping::{build_mass_map, FusionOptions, GridFrame, SensorModel};
    let _ = read_scans(data, "case.log");
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("case.log");
    std::fs::write(&path, data).expect("write case");
    let Ok(reader) = open_log(&path) else { return };
    let Ok(scans) = reader.take(16).collect::<Result<Vec<_>, _>>() else { return };
    let model = SensorModel::default();
    if let Ok(Some(frame)) = GridFrame::around_scans(&scans, 0.05, 0.001, 0.05, 1 << 20, |r| model.is_hit(r)) {
        let map = build_mass_map(&scans, &frame, &model, &FusionOptions::default(), &|_| {});
        assert!(map.cells().iter().all(|m| m.validate().is_ok()));
    }
}

#[test]
fn every_regression_case_returns() {
    let mut cases = 0;
    for (folder, feed) in [
        ("rules", rules as fn(&[u8])),
        ("text_map", text_map),
        ("png", |d| read_as(d, "png")),
        ("ros", ros),
        ("npy", |d| read_as(d, "npy")),
        ("carmen", carmen),
    ] {
        let Ok(entries) = std::fs::read_dir(Path::new(DIR).join(folder)) else { continue };
        let mut files: Vec<_> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
        files.sort();
        for file in files.iter().filter(|f| f.file_name().is_some_and(|n| n != ".keep")) {
            eprintln!("{}", file.display());
            feed(&std::fs::read(file).expect("case"));
            cases += 1;
        }
    }
    assert!(cases >= 2, "the regression cases are missing");
}
