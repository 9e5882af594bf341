//! The frame of a `.npy` mass map, in a sidecar `X.frame.json` beside `X.npy`
//! (an array has no room for it): resolution, origin and the map's size, so
//! that a sidecar left from another map is caught instead of trusted.

use super::error::FormatError;
use crate::map::MapFrame;
use std::path::{Path, PathBuf};

/// What the sidecar file holds.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Sidecar {
    resolution: f64,
    origin: [f64; 3],
    width: u32,
    height: u32,
}

/// The sidecar of `npy`: `X.npy` → `X.frame.json`.
pub fn sidecar_for(npy: &Path) -> PathBuf {
    npy.with_extension("frame.json")
}

/// The sidecar's bytes for a `width` × `height` map.
pub fn sidecar_bytes(frame: &MapFrame, width: u32, height: u32) -> Vec<u8> {
    let sidecar = Sidecar { resolution: frame.resolution, origin: frame.origin, width, height };
    let mut text = serde_json::to_string_pretty(&sidecar).unwrap_or_default();
    text.push('\n');
    text.into_bytes()
}

/// Removes the sidecar an earlier map left at `npy` after a map without a frame
/// was written there: kept, it would give the new map the old one's frame
/// whenever the two have the same size (a size mismatch is caught on reading).
///
/// # Errors
/// [`FormatError::Write`] naming the sidecar when it exists and cannot be removed.
pub fn remove_stale_sidecar(npy: &Path) -> Result<(), FormatError> {
    let path = sidecar_for(npy);
    super::output::remove_file(&path).map_err(|e| FormatError::write(&path, e))
}

/// The frame of the `width` × `height` map at `npy`, if a sidecar is beside it.
///
/// # Errors
/// Those of [`super::read_text`] for the sidecar; [`FormatError::Frame`] with line and column when it is not the
/// expected JSON or its resolution or origin is out of range; [`FormatError::FrameMismatch`] when it records another
/// size.
pub fn read_sidecar(npy: &Path, width: u32, height: u32) -> Result<Option<MapFrame>, FormatError> {
    let path = sidecar_for(npy);
    if !path.exists() {
        return Ok(None);
    }
    let text = super::read_text(&path)?;
    let bad =
        |line: usize, column: usize, problem: String| FormatError::Frame { path: path.clone(), line, column, problem };
    let sidecar: Sidecar = serde_json::from_str(&text).map_err(|e| {
        // serde_json ends its message with the position, which the error already names.
        let message = e.to_string();
        let position = format!(" at line {} column {}", e.line(), e.column());
        bad(e.line(), e.column(), message.strip_suffix(&position).unwrap_or(&message).to_string())
    })?;
    let frame = MapFrame::checked(sidecar.resolution, sidecar.origin)
        .ok_or_else(|| bad(1, 1, "the resolution must be a positive number and the origin finite".to_string()))?;
    if (sidecar.width, sidecar.height) != (width, height) {
        return Err(FormatError::FrameMismatch {
            frame: path,
            map: npy.to_path_buf(),
            frame_width: sidecar.width,
            frame_height: sidecar.height,
            width,
            height,
        });
    }
    Ok(Some(frame))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sidecar_round_trips_and_a_stale_one_is_caught() {
        let dir = tempfile::tempdir().expect("tempdir");
        let npy = dir.path().join("m.npy");
        assert_eq!(read_sidecar(&npy, 3, 2).expect("none"), None);
        let frame = MapFrame::checked(0.1, [-10.25, 3.0, 0.5]).expect("frame");
        std::fs::write(sidecar_for(&npy), sidecar_bytes(&frame, 3, 2)).expect("write");
        assert_eq!(read_sidecar(&npy, 3, 2).expect("read"), Some(frame));
        assert!(matches!(read_sidecar(&npy, 4, 2), Err(FormatError::FrameMismatch { .. })));
        std::fs::write(sidecar_for(&npy), "{\"resolution\": 0.1,\n \"origin\": [1, 2]}").expect("write");
        match read_sidecar(&npy, 3, 2) {
            Err(FormatError::Frame { line, .. }) => assert_eq!(line, 2),
            other => panic!("expected a frame error, got {other:?}"),
        }
    }
}
