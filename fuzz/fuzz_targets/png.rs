//! The `.png` map reader (paper colours), through a file as the CLI reads it.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::io::Write;

fuzz_target!(|data: &[u8]| {
    let Ok(mut file) = tempfile::Builder::new().suffix(".png").tempfile() else { return };
    if file.write_all(data).is_ok() {
        if let Ok(map) = gridlore::format::read_map(file.path()) {
            assert!(map.width() > 0 && map.height() > 0);
        }
    }
});
