//! ROS map_server maps: a YAML file and the PGM (or PNG) image it names.
//! Input: two bytes (little-endian) giving the YAML's length, the YAML, then
//! the image bytes, written as `map.pgm` (or `map.png` when the YAML says so).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The PGM decoder alone, on all of the bytes.
    let _ = gridlore::format::pgm::decode(data);
    let Some((len, rest)) = data.split_first_chunk::<2>() else { return };
    let len = (u16::from_le_bytes(*len) as usize).min(rest.len());
    let (yaml, image) = rest.split_at(len);
    let Ok(dir) = tempfile::tempdir() else { return };
    let is_png = yaml.windows(4).any(|w| w == b".png");
    let image_name = if is_png { "map.png" } else { "map.pgm" };
    if std::fs::write(dir.path().join(image_name), image).is_err() {
        return;
    }
    let path = dir.path().join("map.yaml");
    if std::fs::write(&path, yaml).is_ok() {
        if let Ok(map) = gridlore::format::read_map(&path) {
            assert!(map.width() > 0 && map.height() > 0);
        }
    }
});
