//! The CARMEN log reader, plain and gzip (told by the magic bytes), and the
//! grid sized from what it read: no input may panic, abort or allocate a grid
//! beyond the bound given.
#![no_main]

use gridlore::mapping::carmen::{open_log, read_scans};
use gridlore::mapping::{build_mass_map, FusionOptions, GridFrame, SensorModel};
use libfuzzer_sys::fuzz_target;
use std::io::Write;

fuzz_target!(|data: &[u8]| {
    let _ = read_scans(data, "case.log");
    let Ok(mut file) = tempfile::Builder::new().suffix(".log").tempfile() else { return };
    if file.write_all(data).is_err() || file.flush().is_err() {
        return;
    }
    let Ok(reader) = open_log(file.path()) else { return };
    let Ok(scans) = reader.take(16).collect::<Result<Vec<_>, _>>() else { return };
    let model = SensorModel::default();
    // 2^16 cells at most: larger grids are the same code, only slower under ASan
    // (a 383k-cell grid took over 10 s on a loaded machine, and libFuzzer calls that a hang).
    if let Ok(Some(frame)) = GridFrame::around_scans(&scans, 0.05, 0.001, 0.05, 1 << 16, |r| model.is_hit(r)) {
        assert!(frame.width as u64 * frame.height as u64 <= 1 << 16);
        let map = build_mass_map(&scans, &frame, &model, &FusionOptions::default(), &|_| {});
        assert!(map.cells().iter().all(|m| m.validate().is_ok()));
    }
});
