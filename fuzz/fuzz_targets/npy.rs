//! The `.npy` mass map reader: header parsing, size checks, mass validation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::io::Write;

fuzz_target!(|data: &[u8]| {
    let Ok(mut file) = tempfile::Builder::new().suffix(".npy").tempfile() else { return };
    if file.write_all(data).is_ok() && file.flush().is_ok() {
        if let Ok(gridlore::format::AnyMap::Mass(map)) = gridlore::format::read_map(file.path()) {
            // Every cell that was read is a valid mass.
            assert!(map.cells().iter().all(|m| m.validate().is_ok()));
        }
    }
});
