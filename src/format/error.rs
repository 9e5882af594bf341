//! Errors of reading and writing map files. Every variant names the file;
//! text errors carry the line and column, grid errors the cell (x, y).

use crate::map::{Cell, MassError};
use miette::{Diagnostic, NamedSource, SourceSpan};
use std::io;
use std::path::PathBuf;

#[derive(Debug, thiserror::Error, Diagnostic)]
pub enum FormatError {
    #[error("`{}` does not exist", path.display())]
    #[diagnostic(code(gridlore::format::not_found))]
    NotFound { path: PathBuf },

    #[error("`{}` is a directory, not a map file", path.display())]
    #[diagnostic(code(gridlore::format::is_directory))]
    IsDirectory { path: PathBuf },

    #[error("cannot read `{}`: {error}", path.display())]
    #[diagnostic(code(gridlore::format::read))]
    Read { path: PathBuf, error: io::Error },

    #[error("cannot write `{}`: {error}", path.display())]
    #[diagnostic(code(gridlore::format::write))]
    Write { path: PathBuf, error: io::Error },

    #[error("`{}` has no known map format", path.display())]
    #[diagnostic(
        code(gridlore::format::unknown_extension),
        help("use .map (text), .png (picture), .yaml (ROS map_server) or .npy (mass map)")
    )]
    UnknownExtension { path: PathBuf },

    #[error(transparent)]
    #[diagnostic(transparent)]
    Text(Box<TextError>),

    #[error("`{}`: line {line}, column {column}: not UTF-8 text", path.display())]
    #[diagnostic(
        code(gridlore::format::not_utf8),
        help("text maps, YAML and rules files must be UTF-8 (a UTF-8 byte order mark is fine)")
    )]
    NotUtf8 { path: PathBuf, line: usize, column: usize },

    #[error("`{}` is not a readable PNG picture: {error}", path.display())]
    #[diagnostic(code(gridlore::format::png))]
    Png { path: PathBuf, error: image::ImageError },

    #[error(
        "`{}`: pixel ({px}, {py}) (cell {cell}) has colour ({}, {}, {}), which is no map colour",
        path.display(), rgb[0], rgb[1], rgb[2]
    )]
    #[diagnostic(
        code(gridlore::format::unknown_colour),
        help("map pictures use black (occupied), white (empty), grey 128 (unknown) and red (conflict)")
    )]
    UnknownColour { path: PathBuf, px: u32, py: u32, cell: Cell, rgb: [u8; 3] },

    #[error("`{}`: {problem}", path.display())]
    #[diagnostic(code(gridlore::format::pgm))]
    Pgm { path: PathBuf, problem: PgmProblem },

    #[error("`{}`: line {line}: {problem}", path.display())]
    #[diagnostic(code(gridlore::format::yaml))]
    Yaml { path: PathBuf, line: usize, problem: YamlProblem },

    #[error("`{}`: {problem}", path.display())]
    #[diagnostic(code(gridlore::format::ros))]
    Ros { path: PathBuf, problem: YamlProblem },

    #[error("`{}`: {problem}", path.display())]
    #[diagnostic(code(gridlore::format::npy))]
    Npy { path: PathBuf, problem: NpyProblem },

    #[error("`{}`: cell {cell}: {problem}", path.display())]
    #[diagnostic(
        code(gridlore::format::bad_mass),
        help("each cell needs four masses m(∅), m(e), m(o), m(Θ), none negative or NaN, summing to 1")
    )]
    BadMass { path: PathBuf, cell: Cell, problem: MassError },

    #[error("`{}`: the map has no cells", path.display())]
    #[diagnostic(code(gridlore::format::empty_map))]
    EmptyMap { path: PathBuf },

    #[error("`{}`: line {line}, column {column}: {problem}", path.display())]
    #[diagnostic(
        code(gridlore::format::frame),
        help("a frame file is JSON: {{\"resolution\": 0.05, \"origin\": [x, y, yaw], \"width\": W, \"height\": H}}")
    )]
    Frame { path: PathBuf, line: usize, column: usize, problem: String },

    #[error("`{}` is the frame of a {frame_width} × {frame_height} map, but `{}` has {width} × {height} cells", frame.display(), map.display())]
    #[diagnostic(
        code(gridlore::format::frame_mismatch),
        help("the frame file is left from another map: delete it, or write the map again with its frame")
    )]
    FrameMismatch { frame: PathBuf, map: PathBuf, frame_width: u32, frame_height: u32, width: u32, height: u32 },

    #[error("`{}`: {width} × {height} cells is too large", path.display())]
    #[diagnostic(code(gridlore::format::too_large))]
    TooLarge { path: PathBuf, width: u64, height: u64 },
}

/// A problem at a line and column of a text map, with the text for the report.
#[derive(Debug, thiserror::Error, Diagnostic)]
#[error("`{}`: line {line}, column {column}: {problem}", path.display())]
#[diagnostic(code(gridlore::format::text))]
pub struct TextError {
    pub path: PathBuf,
    pub line: usize,
    pub column: usize,
    pub problem: TextProblem,
    #[source_code]
    pub source_code: NamedSource<String>,
    #[label("here")]
    pub span: SourceSpan,
    #[help]
    pub help: Option<String>,
}

/// What is wrong at a position of a text map.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TextProblem {
    #[error("unknown cell character `{0}`")]
    UnknownChar(char),
    #[error("row has {found} cells, the first row has {expected}")]
    RaggedRow { expected: usize, found: usize },
}

/// What is wrong with a PGM picture.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PgmProblem {
    #[error("not a PGM picture (it starts with neither `P2` nor `P5`)")]
    BadMagic,
    #[error("header: expected the {0} as a decimal number")]
    BadHeaderNumber(&'static str),
    #[error("maxval {0} is outside 1..=65535")]
    BadMaxval(u64),
    #[error("truncated: {expected} pixels expected, data ends after {found}")]
    Truncated { expected: u64, found: u64 },
    #[error("pixel ({px}, {py}) has value {value}, above maxval {maxval}")]
    ValueAboveMaxval { px: u32, py: u32, value: u32, maxval: u32 },
    #[error("pixel ({px}, {py}): expected a decimal number")]
    BadAsciiPixel { px: u32, py: u32 },
}

/// What is wrong with a ROS map_server YAML file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum YamlProblem {
    #[error("expected `key: value`")]
    NotKeyValue,
    #[error("key `{0}` appears twice")]
    DuplicateKey(String),
    #[error("`{key}`: `{value}` is not {expected}")]
    BadValue { key: &'static str, value: String, expected: &'static str },
    #[error("required key `{0}` is missing")]
    MissingKey(&'static str),
    #[error("mode `{0}` is not supported (use `trinary` or `scale`)")]
    UnsupportedMode(String),
    #[error("thresholds must satisfy 0 ≤ free_thresh ({free}) ≤ occupied_thresh ({occupied}) ≤ 1")]
    BadThresholds { free: f64, occupied: f64 },
    #[error("image `{0}` must be a .pgm or .png file")]
    UnsupportedImage(String),
}

/// What is wrong with a `.npy` mass map.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NpyProblem {
    #[error("not a .npy file (the magic string `\\x93NUMPY` is missing)")]
    BadMagic,
    #[error("unsupported .npy format version {0}.{1}")]
    BadVersion(u8, u8),
    #[error("truncated header")]
    TruncatedHeader,
    #[error("malformed header `{0}`")]
    BadHeader(String),
    #[error("dtype `{0}` is not supported (use float64 `<f8`/`>f8` or float32 `<f4`/`>f4`)")]
    BadDtype(String),
    #[error("array is in Fortran order; mass maps are stored in C order")]
    FortranOrder,
    #[error("shape {0:?} is not (height, width, 4)")]
    BadShape(Vec<u64>),
    #[error("truncated: {expected} data bytes expected, the file holds {found}")]
    Truncated { expected: u64, found: u64 },
    #[error("{extra} bytes after the end of the array")]
    TrailingBytes { extra: u64 },
}

impl FormatError {
    pub(crate) fn read(path: &std::path::Path, error: io::Error) -> FormatError {
        FormatError::Read { path: path.to_path_buf(), error }
    }

    pub(crate) fn write(path: &std::path::Path, error: io::Error) -> FormatError {
        FormatError::Write { path: path.to_path_buf(), error }
    }

    pub(crate) fn npy(path: &std::path::Path, problem: NpyProblem) -> FormatError {
        FormatError::Npy { path: path.to_path_buf(), problem }
    }

    pub(crate) fn pgm(path: &std::path::Path, problem: PgmProblem) -> FormatError {
        FormatError::Pgm { path: path.to_path_buf(), problem }
    }
}
