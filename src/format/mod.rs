//! Map file formats, chosen by file extension:
//!
//! | extension | content | module |
//! |---|---|---|
//! | `.map` | categorical text map | [`text`] |
//! | `.png` | categorical picture in the paper's colours | [`picture`] |
//! | `.yaml`, `.yml` | ROS map_server map (YAML + PGM/PNG image) | [`ros`], [`pgm`] |
//! | `.npy` | mass map, float array (h, w, 4), or categorical, uint8 state codes (h, w) | [`npy`] |
//!
//! A map's metric frame (resolution, origin) lives in the ROS YAML, or for
//! `.npy` in a sidecar `X.frame.json` ([`frame`]); `.map` and `.png` have none.
//!
//! Every file stores rows top-down (the first row is y = h−1, SEMANTICS §2);
//! the grids in memory are bottom row first. Readers and writers translate.

pub mod bag;
mod error;
pub mod frame;
pub mod npy;
pub mod output;
pub mod pgm;
pub mod picture;
pub mod ros;
pub mod text;
pub mod wcnf;
mod yaml;

pub use error::{FormatError, NpyProblem, PgmProblem, TextError, TextProblem, YamlProblem};
pub use text::{parse_text_map, to_text_map};

use crate::format::output::write_atomically;
use crate::map::evidence::Evidence;
use crate::map::{CategoricalMap, MapFrame, Mass, MassMap};
use std::fs::File;
use std::path::{Path, PathBuf};

/// A map as read from a file: categorical formats give categorical maps, `.npy` masses (or states, for state codes).
#[derive(Clone, Debug, PartialEq)]
pub enum AnyMap {
    /// From a `.map`, `.png`, ROS `.yaml` or uint8 `.npy` file: one state per cell.
    Categorical(CategoricalMap),
    /// From a float `.npy` file (or a graded ROS map): four masses per cell.
    Mass(MassMap),
}

impl AnyMap {
    /// Width in cells.
    pub fn width(&self) -> u32 {
        match self {
            AnyMap::Categorical(m) => m.width(),
            AnyMap::Mass(m) => m.width(),
        }
    }

    /// Height in cells.
    pub fn height(&self) -> u32 {
        match self {
            AnyMap::Categorical(m) => m.height(),
            AnyMap::Mass(m) => m.height(),
        }
    }

    /// The categorical map: a mass map is categorized cell by cell (Eq. 8).
    pub fn into_categorical(self) -> CategoricalMap {
        match self {
            AnyMap::Categorical(m) => m,
            AnyMap::Mass(m) => crate::map::categorize(&m),
        }
    }

    /// The mass map: a categorical map puts all mass on each cell's state.
    pub fn into_mass(self) -> MassMap {
        match self {
            AnyMap::Categorical(m) => m.map(|s| Mass::categorical(*s)),
            AnyMap::Mass(m) => m,
        }
    }
}

/// The file formats, as told by the extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `.map`: the text map of SEMANTICS §2.3.
    Text,
    /// `.png`: a picture in the paper's colours (SEMANTICS §2.4).
    Picture,
    /// `.yaml` or `.yml`: a ROS map_server YAML and its PGM or PNG image (SEMANTICS §2.5).
    Ros,
    /// `.npy`: a NumPy array of masses or of state codes (SEMANTICS §2.6).
    Npy,
}

impl Format {
    /// The format of `path` by its extension (case-insensitive).
    ///
    /// # Errors
    /// [`FormatError::UnknownExtension`] when the extension is missing or none of `.map`, `.png`, `.yaml`, `.yml`,
    /// `.npy`.
    ///
    /// An output may also be `FORMAT:-`, standard output in that format, as ImageMagick spells it:
    /// `map:-`, `png:-` or `npy:-` ([`destination`]); `yaml:-` is [`FormatError::RosToStream`].
    pub fn of(path: &Path) -> Result<Format, FormatError> {
        let unknown = || FormatError::UnknownExtension { path: path.to_path_buf() };
        if let Some(word) = stream_format(path) {
            return match Format::named(word).ok_or_else(unknown)? {
                Format::Ros => Err(FormatError::RosToStream),
                format => Ok(format),
            };
        }
        path.extension().and_then(|e| e.to_str()).and_then(Format::named).ok_or_else(unknown)
    }

    /// The format an extension (or the `FORMAT` of `FORMAT:-`) names, case-insensitively.
    fn named(word: &str) -> Option<Format> {
        match word.to_ascii_lowercase().as_str() {
            "map" => Some(Format::Text),
            "png" => Some(Format::Picture),
            "yaml" | "yml" => Some(Format::Ros),
            "npy" => Some(Format::Npy),
            _ => None,
        }
    }
}

/// The `FORMAT` of an output path `FORMAT:-`.
fn stream_format(path: &Path) -> Option<&str> {
    path.to_str()?.strip_suffix(":-").filter(|w| !w.is_empty() && w.chars().all(|c| c.is_ascii_alphanumeric()))
}

/// Where the bytes written for the output `path` go: `-` (standard output) for `FORMAT:-`, else `path`.
pub fn destination(path: &Path) -> &Path {
    if stream_format(path).is_some() {
        Path::new("-")
    } else {
        path
    }
}

/// How maps are read where a format leaves a choice.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// What a ROS map's observed cells between the thresholds become (SEMANTICS §2.5).
    pub ambiguous: ros::Ambiguous,
    /// Pictures whose header gives more pixels than this are refused before they are decoded (the playground's
    /// `--max-cells`); `None`: up to [`picture::MAX_PICTURE_CELLS`].
    pub max_cells: Option<u64>,
    /// Pictures whose decoding would allocate more bytes than this are refused before they are decoded (the command
    /// line's memory limit); `None`: what the picture's size needs.
    pub max_decode_bytes: Option<u64>,
}

/// Reads a map of any format (by extension), with the default [`ReadOptions`].
///
/// # Errors
/// Those of [`read_map_with`].
pub fn read_map(path: &Path) -> Result<AnyMap, FormatError> {
    read_map_with(path, &ReadOptions::default())
}

/// Reads a map of any format (by extension).
///
/// # Errors
/// [`FormatError::UnknownExtension`] for an unknown extension, else the errors of the format's reader: [`text::read`],
/// [`picture::read`], [`ros::read`] or [`npy::read_any`] (missing file, malformed content, ...).
pub fn read_map_with(path: &Path, options: &ReadOptions) -> Result<AnyMap, FormatError> {
    match Format::of(path)? {
        Format::Text => text::read(path).map(AnyMap::Categorical),
        Format::Picture => picture::read_with(path, options).map(AnyMap::Categorical),
        Format::Ros => ros::read(path, options),
        Format::Npy => npy::read_any(path),
    }
}

/// Reads a categorical map; a mass map (`.npy`, a graded ROS map) is categorized.
///
/// # Errors
/// Those of [`read_map`].
pub fn read_categorical(path: &Path) -> Result<CategoricalMap, FormatError> {
    read_map(path).map(AnyMap::into_categorical)
}

/// A map as the rules read it: its states, and when it is a mass map the
/// masses `mass(...)` tests read, quantised ([`Evidence`]); `None` for a categorical map.
pub fn fused(map: AnyMap) -> (CategoricalMap, Option<Evidence>) {
    match map {
        AnyMap::Categorical(m) => (m, None),
        AnyMap::Mass(m) => {
            let evidence = Evidence::of_masses(&m);
            (AnyMap::Mass(m).into_categorical(), Some(evidence))
        }
    }
}

/// Reads a fused map for the rules ([`fused`]).
///
/// # Errors
/// Those of [`read_map`].
pub fn read_fused(path: &Path) -> Result<(CategoricalMap, Option<Evidence>), FormatError> {
    Ok(fused(read_map(path)?))
}

/// Reads a mass map; a categorical format gives categorical masses.
///
/// # Errors
/// Those of [`read_map`].
pub fn read_mass(path: &Path) -> Result<MassMap, FormatError> {
    read_map(path).map(AnyMap::into_mass)
}

/// The metric frame of the `width` × `height` map at `path`, if its format
/// keeps one: a ROS YAML's resolution and origin, a `.npy`'s sidecar.
///
/// # Errors
/// [`FormatError::UnknownExtension`] for an unknown extension; for a ROS map, the errors of [`read_text`] and
/// [`ros::parse_yaml`] on the YAML; for a `.npy`, those of [`frame::read_sidecar`] (a bad or stale sidecar).
pub fn read_frame(path: &Path, width: u32, height: u32) -> Result<Option<MapFrame>, FormatError> {
    match Format::of(path)? {
        Format::Text | Format::Picture => Ok(None),
        Format::Ros => {
            let meta = ros::parse_yaml(&read_text(path)?, path)?;
            Ok(Some(MapFrame { resolution: meta.resolution, origin: meta.origin }))
        }
        Format::Npy => frame::read_sidecar(path, width, height),
    }
}

/// Writes a categorical map in the format of `path`'s extension (`.npy` gets
/// categorical masses), with its frame where the format keeps one. Returns
/// warnings for the user, e.g. cells the format cannot hold.
///
/// # Errors
/// [`FormatError::UnknownExtension`] for an unknown extension, or [`FormatError::Write`] naming the file (the map, a
/// ROS map's image or a `.npy`'s sidecar) that cannot be written.
pub fn write_categorical(
    path: &Path,
    map: &CategoricalMap,
    frame: Option<&MapFrame>,
) -> Result<Vec<String>, FormatError> {
    let format = Format::of(path)?;
    let path = destination(path);
    match format {
        Format::Text => {
            let text = to_text_map(map);
            write_atomically(path, |w| std::io::Write::write_all(w, text.as_bytes()))
                .map_err(|e| FormatError::write(path, e))?;
            Ok(Vec::new())
        }
        Format::Picture => picture::write(path, map).map(|()| Vec::new()),
        Format::Ros => ros::write(path, map, frame),
        Format::Npy => npy::write(path, &map.map(|s| Mass::categorical(*s)), frame).map(|()| Vec::new()),
    }
}

/// Writes a mass map as `.npy` float64 (and its frame's sidecar, if given).
///
/// # Errors
/// [`FormatError::Write`] naming the `.npy` or its sidecar when either cannot be written (the extension is not
/// checked).
pub fn write_mass(path: &Path, map: &MassMap, frame: Option<&MapFrame>) -> Result<(), FormatError> {
    npy::write(destination(path), map, frame)
}

/// Every file that writing a map to `path` may create (a ROS map also writes
/// its image, a `.npy` its frame's sidecar).
pub fn output_files(path: &Path) -> Vec<PathBuf> {
    if destination(path) != path {
        return vec![PathBuf::from("-")];
    }
    let mut files = vec![path.to_path_buf()];
    match Format::of(path) {
        Ok(Format::Ros) => files.push(ros::image_path_for(path)),
        Ok(Format::Npy) => files.push(frame::sidecar_for(path)),
        _ => {}
    }
    files
}

/// Every file that reading the map at `path` reads (a ROS map also reads its image).
pub fn input_files(path: &Path) -> Vec<PathBuf> {
    let mut files = vec![path.to_path_buf()];
    match Format::of(path) {
        Ok(Format::Ros) => {
            if let Ok(meta) = read_text(path).and_then(|t| ros::parse_yaml(&t, path)) {
                files.push(meta.image);
            }
        }
        Ok(Format::Npy) if frame::sidecar_for(path).exists() => files.push(frame::sidecar_for(path)),
        _ => {}
    }
    files
}

/// Opens a file for reading, telling a missing file and a directory apart from other errors.
pub(crate) fn open(path: &Path) -> Result<File, FormatError> {
    match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(FormatError::NotFound { path: path.to_path_buf() })
        }
        Err(e) => return Err(FormatError::read(path, e)),
        Ok(m) if m.is_dir() => return Err(FormatError::IsDirectory { path: path.to_path_buf() }),
        Ok(_) => {}
    }
    File::open(path).map_err(|e| FormatError::read(path, e))
}

/// The whole file as bytes.
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>, FormatError> {
    let mut file = open(path)?;
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut file, &mut bytes).map_err(|e| FormatError::read(path, e))?;
    Ok(bytes)
}

/// What a path names when it is not a regular file or a folder, in words.
fn file_kind(m: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = m.file_type();
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    let _ = m;
    "not a regular file"
}

/// A regular file's whole text, of at most `limit` bytes, without a leading byte order mark: what an `include`
/// reads. A device, FIFO or socket is refused before it is opened (reading one could block, or never end), and a
/// file that grows past the limit while read is refused too.
///
/// # Errors
/// Those of [`read_text`], [`FormatError::NotRegularFile`] and [`FormatError::FileTooLarge`].
pub fn read_regular_text(path: &Path, limit: u64) -> Result<String, FormatError> {
    let too_large = || FormatError::FileTooLarge { path: path.to_path_buf(), limit };
    let check = |m: &std::fs::Metadata| {
        if m.is_dir() {
            Err(FormatError::IsDirectory { path: path.to_path_buf() })
        } else if !m.is_file() {
            Err(FormatError::NotRegularFile { path: path.to_path_buf(), kind: file_kind(m) })
        } else if m.len() > limit {
            Err(too_large())
        } else {
            Ok(())
        }
    };
    match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(FormatError::NotFound { path: path.to_path_buf() })
        }
        Err(e) => return Err(FormatError::read(path, e)),
        Ok(m) => check(&m)?,
    }
    let file = File::open(path).map_err(|e| FormatError::read(path, e))?;
    // Swapped for a FIFO between the look and the open: the open file is looked at again.
    check(&file.metadata().map_err(|e| FormatError::read(path, e))?)?;
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut std::io::Read::take(file, limit + 1), &mut bytes)
        .map_err(|e| FormatError::read(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    text_of(path, bytes)
}

/// The whole file as UTF-8 text, without a leading byte order mark.
///
/// # Errors
/// [`FormatError::NotFound`] when the file does not exist, [`FormatError::IsDirectory`] for a folder,
/// [`FormatError::Read`] when reading fails, [`FormatError::NotUtf8`] with the line and column of the first byte that
/// is not UTF-8.
pub fn read_text(path: &Path) -> Result<String, FormatError> {
    text_of(path, read_bytes(path)?)
}

/// `bytes` read from `path` as UTF-8 text, without a leading byte order mark.
fn text_of(path: &Path, bytes: Vec<u8>) -> Result<String, FormatError> {
    match String::from_utf8(bytes) {
        Ok(mut text) => {
            if text.starts_with('\u{feff}') {
                text.drain(..'\u{feff}'.len_utf8());
            }
            Ok(text)
        }
        Err(e) => {
            let bytes = e.as_bytes();
            let bad = e.utf8_error().valid_up_to();
            let before = &bytes[..bad];
            let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
            let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let column = String::from_utf8_lossy(&before[line_start..]).chars().count() + 1;
            Err(FormatError::NotUtf8 { path: path.to_path_buf(), line, column })
        }
    }
}
