//! The `.npy` map reader: header parsing, size checks, mass and state-code
//! validation; and the windowed reader, which must agree with it.
#![no_main]

use gridlore::format::npy::NpyWindows;
use gridlore::map::{MapSource, Rect};
use libfuzzer_sys::fuzz_target;
use std::io::Write;

fuzz_target!(|data: &[u8]| {
    let Ok(mut file) = tempfile::Builder::new().suffix(".npy").tempfile() else { return };
    if file.write_all(data).is_err() || file.flush().is_err() {
        return;
    }
    let whole = gridlore::format::read_map(file.path());
    if let Ok(gridlore::format::AnyMap::Mass(map)) = &whole {
        // Every cell that was read is a valid mass.
        assert!(map.cells().iter().all(|m| m.validate().is_ok()));
    }
    // The whole map read as one window: the same cells, or an error alike.
    let window = NpyWindows::open(file.path()).and_then(|w| w.window(Rect::all(w.width(), w.height())));
    match (whole, window) {
        (Ok(map), Ok(window)) => {
            let (states, evidence) = gridlore::format::fused(map);
            assert_eq!(window.map, states);
            assert_eq!(window.evidence, evidence);
        }
        (Err(_), Err(_)) => {}
        (whole, window) => panic!("the whole read gives {whole:?}, the window {window:?}"),
    }
});
