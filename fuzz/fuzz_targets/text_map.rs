//! The text `.map` reader: from a string and from a file (UTF-8 check, BOM).
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::io::Write;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        match gridlore::format::parse_text_map(text) {
            Ok(map) => {
                // A map that was read writes back to text that reads as the same map.
                let again = gridlore::format::parse_text_map(&gridlore::format::to_text_map(&map));
                assert_eq!(again.ok().as_ref(), Some(&map));
            }
            // Rendering the diagnostic (spans into the text) must not panic either.
            Err(e) => drop(format!("{:?}", miette::Report::new(e))),
        }
    }
    let Ok(mut file) = tempfile::Builder::new().suffix(".map").tempfile() else { return };
    if file.write_all(data).is_ok() {
        let _ = gridlore::format::read_map(file.path());
    }
});
