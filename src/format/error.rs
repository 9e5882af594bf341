//! Errors of reading and writing map files. Every variant names the file;
//! text errors carry the line and column, grid errors the cell (x, y).

use crate::map::{Cell, MassError, Rect};
use miette::{Diagnostic, NamedSource, SourceSpan};
use std::io;
use std::path::PathBuf;

/// A problem reading or writing a map file (or reading a rules file), naming the file.
#[derive(Debug, thiserror::Error, Diagnostic)]
pub enum FormatError {
    /// The file does not exist: `ofice.map` for `office.map`.
    #[error("`{}` does not exist", path.display())]
    #[diagnostic(code(gridlore::format::not_found))]
    NotFound {
        /// The path as given.
        path: PathBuf,
    },

    /// The path names a directory: a folder called `office.map`.
    #[error("`{}` is a directory, not a map file", path.display())]
    #[diagnostic(code(gridlore::format::is_directory))]
    IsDirectory {
        /// The directory.
        path: PathBuf,
    },

    /// Reading fails after the file was found: no permission to read `office.map`.
    #[error("cannot read `{}`: {error}", path.display())]
    #[diagnostic(code(gridlore::format::read))]
    Read {
        /// The file.
        path: PathBuf,
        /// The error of the operating system.
        error: io::Error,
    },

    /// Writing fails: the folder of `out/office.png` does not exist or is read-only, or the disk is full.
    #[error("cannot write `{}`: {error}", path.display())]
    #[diagnostic(code(gridlore::format::write))]
    Write {
        /// The file being written.
        path: PathBuf,
        /// The error of the operating system.
        error: io::Error,
    },

    /// The extension names no map format: `office.bmp`, or `office` without one.
    #[error("`{}` has no known map format", path.display())]
    #[diagnostic(
        code(gridlore::format::unknown_extension),
        help("use .map (text), .png (picture), .yaml (ROS map_server) or .npy (mass map); for standard output `map:-`, `png:-` or `npy:-`")
    )]
    UnknownExtension {
        /// The file.
        path: PathBuf,
    },

    /// A ROS map asked for on standard output (`-o yaml:-`): it is two files, a YAML and an image.
    #[error("a ROS map is two files (a YAML and its image) and cannot go to standard output")]
    #[diagnostic(
        code(gridlore::format::ros_to_stream),
        help("write it to a file (`-o map.yaml`), or stream another format: `map:-`, `png:-` or `npy:-`")
    )]
    RosToStream,

    /// A bad character or a ragged row in a text map: `#.x.`, or a row `..` under `...`.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Text(Box<TextError>),

    /// A text file that is not UTF-8: a `.map` saved as Latin-1 with `é` in a comment.
    #[error("`{}`: line {line}, column {column}: not UTF-8 text", path.display())]
    #[diagnostic(
        code(gridlore::format::not_utf8),
        help("text maps, YAML and rules files must be UTF-8 (a UTF-8 byte order mark is fine)")
    )]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// The line of the first invalid byte, 1-based.
        line: usize,
        /// The column of the first invalid byte, 1-based, in characters.
        column: usize,
    },

    /// A `.png` that does not decode: a JPEG renamed `office.png`, or a truncated file.
    #[error("`{}` is not a readable PNG picture: {error}", path.display())]
    #[diagnostic(code(gridlore::format::png))]
    Png {
        /// The picture (a ROS map's image too).
        path: PathBuf,
        /// The decoder's error.
        error: image::ImageError,
    },

    /// A pixel of a `.png` map in no map colour: blue `(0, 0, 255)`, or grey 200.
    #[error(
        "`{}`: pixel ({px}, {py}) (cell {cell}) has colour ({}, {}, {}), which is no map colour",
        path.display(), rgb[0], rgb[1], rgb[2]
    )]
    #[diagnostic(
        code(gridlore::format::unknown_colour),
        help("map pictures use black (occupied), white (empty), grey 128 (unknown) and red (conflict)")
    )]
    UnknownColour {
        /// The picture.
        path: PathBuf,
        /// The pixel's column, from the left.
        px: u32,
        /// The pixel's row, from the top.
        py: u32,
        /// The map cell the pixel stands for (rows counted from the bottom).
        cell: Cell,
        /// The pixel's colour.
        rgb: [u8; 3],
    },

    /// A ROS map's PGM image that does not decode: a `P6` colour picture, or fewer pixels than the header says.
    #[error("`{}`: {problem}", path.display())]
    #[diagnostic(code(gridlore::format::pgm))]
    Pgm {
        /// The PGM image.
        path: PathBuf,
        /// What is wrong with it.
        problem: PgmProblem,
    },

    /// A bad line of a ROS map YAML: `resolution: fine`, a line without `:`, a key given twice.
    #[error("`{}`: line {line}: {problem}", path.display())]
    #[diagnostic(code(gridlore::format::yaml))]
    Yaml {
        /// The YAML file.
        path: PathBuf,
        /// The line, 1-based.
        line: usize,
        /// What is wrong on the line.
        problem: YamlProblem,
    },

    /// A ROS map YAML wrong as a whole: no `origin` key, `free_thresh` above `occupied_thresh`, `image: map.jpg`.
    #[error("`{}`: {problem}", path.display())]
    #[diagnostic(code(gridlore::format::ros))]
    Ros {
        /// The YAML file.
        path: PathBuf,
        /// What is wrong.
        problem: YamlProblem,
    },

    /// A `.npy` that is no map: dtype `<i4`, float64 of shape `(20, 30)`, Fortran order, a truncated file.
    #[error("`{}`: {problem}", path.display())]
    #[diagnostic(code(gridlore::format::npy))]
    Npy {
        /// The `.npy` file.
        path: PathBuf,
        /// What is wrong with it.
        problem: NpyProblem,
    },

    /// A `.npy` cell with invalid masses: a NaN, a negative mass, or `[0.5, 0.5, 0.5, 0]` summing to 1.5.
    #[error("`{}`: cell {cell}: {problem}", path.display())]
    #[diagnostic(
        code(gridlore::format::bad_mass),
        help("each cell needs four masses m(∅), m(e), m(o), m(Θ), none negative or NaN, summing to 1")
    )]
    BadMass {
        /// The `.npy` file.
        path: PathBuf,
        /// The first invalid cell in file order (top row first).
        cell: Cell,
        /// What is wrong with its masses.
        problem: MassError,
    },

    /// A cell of a uint8 `.npy` map whose state code is none of 0–3: `7`, or `255`.
    #[error("`{}`: cell {cell}: state code {value} is not 0 (conflict), 1 (empty), 2 (occupied) or 3 (unknown)", path.display())]
    #[diagnostic(
        code(gridlore::format::bad_state_code),
        help("a uint8 .npy map holds one state code per cell, the state's mask: 0 ∅, 1 e, 2 o, 3 Θ")
    )]
    BadStateCode {
        /// The `.npy` file.
        path: PathBuf,
        /// The first invalid cell in file order (top row first).
        cell: Cell,
        /// Its code.
        value: u8,
    },

    /// A window asked of (or put into) a map file that it does not fit in: 10×10 at (95,0) of a 100 × 100 map.
    #[error("`{}`: the window {rect} lies outside the {width} × {height} map", path.display())]
    #[diagnostic(code(gridlore::format::window_outside))]
    WindowOutside {
        /// The map file.
        path: PathBuf,
        /// The window.
        rect: Rect,
        /// The map's width in cells.
        width: u32,
        /// The map's height in cells.
        height: u32,
    },

    /// A window put into a map file with cells of another size than the window's: a 5 × 5 part for a 4×4 window.
    #[error("`{}`: the window {rect} was given {width} × {height} cells", path.display())]
    #[diagnostic(code(gridlore::format::window_size))]
    WindowSize {
        /// The map file.
        path: PathBuf,
        /// The window.
        rect: Rect,
        /// The width of the cells given.
        width: u32,
        /// The height of the cells given.
        height: u32,
    },

    /// A map written a window at a time to standard output, a device or a FIFO: it writes at offsets.
    #[error("`{}` is not a regular file: a map written a window at a time needs one", path.display())]
    #[diagnostic(code(gridlore::format::needs_regular_file), help("write to a file, then copy it where it should go"))]
    NeedsRegularFile {
        /// The output.
        path: PathBuf,
    },

    /// A map written a window at a time whose windows left cells unwritten: the tiles missed a row.
    #[error("`{}`: cell {cell} was never written (the windows put do not cover the map)", path.display())]
    #[diagnostic(code(gridlore::format::not_covered))]
    NotCovered {
        /// The output.
        path: PathBuf,
        /// The first cell no window covers (bottom row first).
        cell: Cell,
    },

    /// A map without cells: a `.map` of comments only, a `.npy` of shape `(0, 5, 4)`.
    #[error("`{}`: the map has no cells", path.display())]
    #[diagnostic(code(gridlore::format::empty_map))]
    EmptyMap {
        /// The map file (for a ROS map, its image).
        path: PathBuf,
    },

    /// A bad sidecar `X.frame.json` beside a `.npy`: not JSON, no `origin`, `"resolution": 0`.
    #[error("`{}`: line {line}, column {column}: {problem}", path.display())]
    #[diagnostic(
        code(gridlore::format::frame),
        help("a frame file is JSON: {{\"resolution\": 0.05, \"origin\": [x, y, yaw], \"width\": W, \"height\": H}}")
    )]
    Frame {
        /// The sidecar.
        path: PathBuf,
        /// 1-based; 1 for a resolution or origin out of range.
        line: usize,
        /// 1-based; 1 for a resolution or origin out of range.
        column: usize,
        /// What is wrong, as serde_json says it (without the position).
        problem: String,
    },

    /// A sidecar left from another map: `m.frame.json` records 40 × 30 cells, `m.npy` has 50 × 30.
    #[error("`{}` is the frame of a {frame_width} × {frame_height} map, but `{}` has {width} × {height} cells", frame.display(), map.display())]
    #[diagnostic(
        code(gridlore::format::frame_mismatch),
        help("the frame file is left from another map: delete it, or write the map again with its frame")
    )]
    FrameMismatch {
        /// The sidecar.
        frame: PathBuf,
        /// The `.npy` it stands beside.
        map: PathBuf,
        /// The width the sidecar records.
        frame_width: u32,
        /// The height the sidecar records.
        frame_height: u32,
        /// The map's width in cells.
        width: u32,
        /// The map's height in cells.
        height: u32,
    },

    /// A picture whose header gives more pixels than the limit allows: the playground's `--max-cells`.
    #[error("`{}` is {width} × {height} = {} cells, more than the limit of {limit} cells", path.display(), u64::from(*width) * u64::from(*height))]
    #[diagnostic(code(gridlore::format::too_many_cells))]
    TooManyCells {
        /// The picture.
        path: PathBuf,
        /// Its width in pixels, from its header.
        width: u32,
        /// Its height in pixels, from its header.
        height: u32,
        /// The limit.
        limit: u64,
    },

    /// A picture whose decoding would allocate more than the memory limit: a small PNG claiming 60000² 16-bit pixels.
    #[error("`{}` is {width} × {height} pixels: decoding it needs {need} bytes, more than the limit of {limit}", path.display())]
    #[diagnostic(
        code(gridlore::format::decode_too_large),
        help(
            "give the map as a smaller file, or on a machine with more memory (an 8-bit PNG needs 1–4 bytes a pixel)"
        )
    )]
    DecodeTooLarge {
        /// The picture.
        path: PathBuf,
        /// Its width in pixels, from its header.
        width: u32,
        /// Its height in pixels, from its header.
        height: u32,
        /// The bytes decoding needs.
        need: u64,
        /// The limit.
        limit: u64,
    },

    /// A file that must be read whole and is not a regular file: `include "/dev/zero"`, a FIFO.
    #[error("`{}` is {kind}, not a regular file", path.display())]
    #[diagnostic(
        code(gridlore::format::not_regular_file),
        help("only regular files are read here (a device or a FIFO could block or never end)")
    )]
    NotRegularFile {
        /// The path.
        path: PathBuf,
        /// What it is instead: `a character device`, `a FIFO`, ...
        kind: &'static str,
    },

    /// A text file larger than its limit: an included rules file of 2 GB.
    #[error("`{}` is larger than {limit} bytes", path.display())]
    #[diagnostic(
        code(gridlore::format::file_too_large),
        help("a rules program is a few kilobytes; is this the file meant?")
    )]
    FileTooLarge {
        /// The path.
        path: PathBuf,
        /// The limit, in bytes.
        limit: u64,
    },

    /// A map too large to hold: a `.png` of more than 2³² pixels, a `.npy` of shape `(5000000000, 1, 4)`.
    #[error("`{}`: {width} × {height} cells is too large", path.display())]
    #[diagnostic(code(gridlore::format::too_large))]
    TooLarge {
        /// The map file.
        path: PathBuf,
        /// The width in cells the file gives.
        width: u64,
        /// The height in cells the file gives.
        height: u64,
    },
}

/// A problem at a line and column of a text map, with the text for the report.
#[derive(Debug, thiserror::Error, Diagnostic)]
#[error("`{}`: line {line}, column {column}: {problem}", path.display())]
#[diagnostic(code(gridlore::format::text))]
pub struct TextError {
    /// The file, or `<text>` for text that comes from no file.
    pub path: PathBuf,
    /// The line, 1-based.
    pub line: usize,
    /// The column, 1-based, in characters.
    pub column: usize,
    /// What is wrong.
    pub problem: TextProblem,
    /// The whole text, shown in the report.
    #[source_code]
    pub source_code: NamedSource<String>,
    /// The bad character, or the whole ragged row.
    #[label("here")]
    pub span: SourceSpan,
    /// The suggestion shown under the message.
    #[help]
    pub help: Option<String>,
}

/// What is wrong at a position of a text map.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TextProblem {
    /// A character that is no cell state: `x` in `#.x.`, or a blank.
    #[error("unknown cell character `{0}`")]
    UnknownChar(char),
    /// A row with another number of cells than the first: `..` under `...`.
    #[error("row has {found} cells, the first row has {expected}")]
    RaggedRow {
        /// The cells of the first row.
        expected: usize,
        /// The cells of this row.
        found: usize,
    },
}

/// What is wrong with a PGM picture.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PgmProblem {
    /// A file that starts with neither `P2` nor `P5`: a `P6` colour picture.
    #[error("not a PGM picture (it starts with neither `P2` nor `P5`)")]
    BadMagic,
    /// A width, height or maxval that is missing or no decimal number: `P5 12x 10 255`.
    #[error("header: expected the {0} as a decimal number")]
    BadHeaderNumber(&'static str),
    /// A maxval of 0 or above 65535: `P5 2 2 0`.
    #[error("maxval {0} is outside 1..=65535")]
    BadMaxval(u64),
    /// Fewer pixels than width × height: `P5 2 2 255` with three data bytes.
    #[error("truncated: {expected} pixels expected, data ends after {found}")]
    Truncated {
        /// The pixels the header gives (width × height).
        expected: u64,
        /// The pixels the data holds.
        found: u64,
    },
    /// A pixel above the maxval: `P2 2 1 10` followed by `3 11`.
    #[error("pixel ({px}, {py}) has value {value}, above maxval {maxval}")]
    ValueAboveMaxval {
        /// The pixel's column, from the left.
        px: u32,
        /// The pixel's row, from the top.
        py: u32,
        /// The pixel's value.
        value: u32,
        /// The header's maxval.
        maxval: u32,
    },
    /// A `P2` pixel that is no decimal number: `P2 2 1 255` followed by `0 x`.
    #[error("pixel ({px}, {py}): expected a decimal number")]
    BadAsciiPixel {
        /// The pixel's column, from the left.
        px: u32,
        /// The pixel's row, from the top.
        py: u32,
    },
}

/// What is wrong with a ROS map_server YAML file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum YamlProblem {
    /// Not YAML, as the parser reports it: an unclosed `[`, a tab in the indentation, a key given twice.
    #[error("not valid YAML: {0}")]
    Syntax(String),
    /// A document that is no mapping of keys to values: `just words`, or a list.
    #[error("expected `key: value`")]
    NotKeyValue,
    /// A key given twice: `resolution:` on two lines.
    #[error("key `{0}` appears twice")]
    DuplicateKey(String),
    /// A value a key cannot take: `resolution: fine`, `origin: [1, 2]`, `negate: maybe`.
    #[error("`{key}`: `{value}` is not {expected}")]
    BadValue {
        /// The key.
        key: &'static str,
        /// The value as written.
        value: String,
        /// What the key takes, such as `a number` or `0 or 1`.
        expected: &'static str,
    },
    /// A required key is absent: no `resolution:` line.
    #[error("required key `{0}` is missing")]
    MissingKey(&'static str),
    /// A `mode` other than `trinary`, `scale` and `raw`: `mode: graded`.
    #[error("mode `{0}` is not a map_server mode (use `trinary`, `scale` or `raw`)")]
    UnsupportedMode(String),
    /// Thresholds out of order: `free_thresh: 0.7` with `occupied_thresh: 0.65`.
    #[error("thresholds must satisfy 0 ≤ free_thresh ({free}) ≤ occupied_thresh ({occupied}) ≤ 1")]
    BadThresholds {
        /// The `free_thresh` value.
        free: f64,
        /// The `occupied_thresh` value.
        occupied: f64,
    },
    /// An image neither `.pgm` nor `.png`: `image: map.jpg`.
    #[error("image `{0}` must be a .pgm or .png file")]
    UnsupportedImage(String),
}

/// What is wrong with a `.npy` map.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NpyProblem {
    /// A file that does not start with `\x93NUMPY`: a CSV file renamed `m.npy`.
    #[error("not a .npy file (the magic string `\\x93NUMPY` is missing)")]
    BadMagic,
    /// A format version other than 1, 2 and 3: a header of version 4.0.
    #[error("unsupported .npy format version {0}.{1}")]
    BadVersion(u8, u8),
    /// A file that ends inside its header.
    #[error("truncated header")]
    TruncatedHeader,
    /// A header dict that does not parse: an unknown key such as `'order'`, or `'shape': [3, 2, 4]`.
    #[error("malformed header `{0}`")]
    BadHeader(String),
    /// An element type other than float64, float32 and uint8: `'descr': '<i4'`.
    #[error(
        "dtype `{0}` is not supported (masses: float64 `<f8`/`>f8` or float32 `<f4`/`>f4`; state codes: uint8 `|u1`)"
    )]
    BadDtype(String),
    /// An array in Fortran order: `'fortran_order': True`.
    #[error("array is in Fortran order; mass maps are stored in C order")]
    FortranOrder,
    /// A float array of a shape other than (height, width, 4): `(20, 30)`, `(20, 30, 3)`.
    #[error("shape {0:?} is not (height, width, 4) (masses; a (height, width) map of state codes is uint8)")]
    BadShape(Vec<u64>),
    /// A uint8 array of a shape other than (height, width): `(20, 30, 4)`.
    #[error("shape {0:?} is not (height, width) (uint8 state codes; masses are float64 or float32)")]
    BadCodesShape(Vec<u64>),
    /// Fewer data bytes than the header's shape and dtype need.
    #[error("truncated: {expected} data bytes expected, the file holds {found}")]
    Truncated {
        /// The data bytes the header's shape and dtype need.
        expected: u64,
        /// The data bytes the file holds after the header.
        found: u64,
    },
    /// More bytes after the array than the header's shape and dtype need.
    #[error("{extra} bytes after the end of the array")]
    TrailingBytes {
        /// The bytes past the end of the array.
        extra: u64,
    },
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
