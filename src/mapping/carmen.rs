//! Streaming reader of CARMEN laser logs (`FLASER` lines with corrected poses),
//! and a writer of such logs for simulated scans ([`write_log`]).
//!
//! Line layout: `FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp
//! ipc_hostname logger_timestamp`. Every other line (`ODOM`, `NEFF`, `PARAM`, comments)
//! is skipped. Gzip-compressed logs are recognised by their magic bytes.

use std::f64::consts::PI;
use std::fs::File;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};

/// A robot pose in the world frame: metres and radians (counter-clockwise from +x).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Metres along the world x axis.
    pub x: f64,
    /// Metres along the world y axis.
    pub y: f64,
    /// Heading in radians, counter-clockwise from +x.
    pub theta: f64,
}

/// One laser scan taken at a known pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Scan {
    /// The (corrected) laser pose of the `x y theta` fields.
    pub pose: Pose,
    /// Angle of the first beam relative to the robot heading.
    pub start_angle: f64,
    /// Angle between neighbouring beams.
    pub angle_step: f64,
    /// Measured ranges in metres, one per beam.
    pub ranges: Vec<f64>,
    /// The `ipc_timestamp` field (seconds), NaN when the line has none.
    pub timestamp: f64,
    /// The line of the log it was read from (1-based; 0 for a scan made in memory).
    pub line: usize,
}

impl Scan {
    /// The direction of beam `i` in the world frame.
    pub fn beam_angle(&self, i: usize) -> f64 {
        self.pose.theta + self.start_angle + self.angle_step * i as f64
    }
}

/// The beam layout of an `n`-beam scan: 180° starting at −90°; an odd count includes
/// both ends (181 → 1° steps, 361 → 0.5°), an even count does not (180 → 1°, 360 → 0.5°).
pub fn beam_layout(n: usize) -> (f64, f64) {
    let intervals = if n % 2 == 1 { n.saturating_sub(1) } else { n };
    (-PI / 2.0, PI / intervals.max(1) as f64)
}

/// What is wrong with a `FLASER` line.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LineError {
    /// The `FLASER` line holds bytes that are not UTF-8 (a corrupted log).
    #[error("the line is not valid UTF-8")]
    NotUtf8,
    /// The line ends before the field named here: `FLASER 3 1.0 2.0` lacks `r_3`.
    #[error("missing field `{0}`")]
    MissingField(String),
    /// A field is not a finite number: `FLASER 1 abc ...`, or a range of `inf`.
    #[error("field `{field}` is not a number: `{text}`")]
    BadNumber {
        /// The field's name (`r_1`, `x`, `odom_theta`).
        field: String,
        /// Its text as found.
        text: String,
    },
    /// The count `n` is not an integer above 0: `FLASER 0 ...` or `FLASER 1.5 ...`.
    #[error("the beam count `{0}` is not a positive integer")]
    BadBeamCount(String),
}

/// Errors of reading a CARMEN log.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum CarmenError {
    /// The log cannot be opened or read: a missing file, or a truncated gzip stream.
    #[error("cannot read `{path}`")]
    #[diagnostic(code(gridlore::mapping::log_read))]
    Io {
        /// The log file.
        path: PathBuf,
        /// The I/O (or gzip) error.
        #[source]
        source: io::Error,
    },
    /// A `FLASER` line does not parse: e.g. `FLASER 2 1.0` (its fields end early).
    #[error("`{path}` line {line}: {reason}")]
    #[diagnostic(
        code(gridlore::mapping::log_line),
        help("a FLASER line is `FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ts host logger_ts`")
    )]
    BadLine {
        /// The log file, or the name given to [`read_scans`].
        path: PathBuf,
        /// The line's number, 1-based.
        line: usize,
        /// What is wrong with it.
        reason: LineError,
    },
}

/// An iterator over the scans of a log, read line by line.
pub struct CarmenReader<R> {
    reader: R,
    path: PathBuf,
    line: usize,
    buf: Vec<u8>,
}

impl<R: BufRead> CarmenReader<R> {
    /// Reads scans from `reader`; `path` names the source in error messages.
    pub fn new(reader: R, path: impl Into<PathBuf>) -> CarmenReader<R> {
        CarmenReader { reader, path: path.into(), line: 0, buf: Vec::new() }
    }
}

impl<R: BufRead> Iterator for CarmenReader<R> {
    type Item = Result<Scan, CarmenError>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            self.buf.clear();
            match self.reader.read_until(b'\n', &mut self.buf) {
                Ok(0) => return None,
                Ok(_) => self.line += 1,
                Err(source) => return Some(Err(CarmenError::Io { path: self.path.clone(), source })),
            }
            let first = self.buf.split(|b| b.is_ascii_whitespace()).next();
            if first != Some(b"FLASER".as_slice()) {
                continue;
            }
            let parsed = std::str::from_utf8(&self.buf).map_err(|_| LineError::NotUtf8).and_then(parse_flaser);
            let parsed = parsed.map(|scan| Scan { line: self.line, ..scan });
            return Some(parsed.map_err(|reason| CarmenError::BadLine {
                path: self.path.clone(),
                line: self.line,
                reason,
            }));
        }
    }
}

/// Opens a log, plain or gzip-compressed.
///
/// # Errors
/// [`CarmenError::Io`] when the file cannot be opened or its first bytes read (e.g. it does not exist, or is a folder).
pub fn open_log(path: &Path) -> Result<CarmenReader<Box<dyn BufRead + Send>>, CarmenError> {
    let io_err = |source| CarmenError::Io { path: path.to_path_buf(), source };
    let mut file = BufReader::new(File::open(path).map_err(io_err)?);
    let is_gzip = file.fill_buf().map_err(io_err)?.starts_with(&[0x1f, 0x8b]);
    let reader: Box<dyn BufRead + Send> =
        if is_gzip { Box::new(BufReader::new(flate2::bufread::MultiGzDecoder::new(file))) } else { Box::new(file) };
    Ok(CarmenReader::new(reader, path))
}

/// Reads every scan of a log into memory (a few MB even for long logs).
///
/// # Errors
/// Those of [`open_log`]; [`CarmenError::Io`] when reading fails (a truncated or corrupt gzip stream);
/// [`CarmenError::BadLine`] with the line number of the first `FLASER` line that does not parse ([`LineError`]).
pub fn read_log(path: &Path) -> Result<Vec<Scan>, CarmenError> {
    open_log(path)?.collect()
}

/// Reads scans from any reader (for example an in-memory log in tests).
///
/// # Errors
/// [`CarmenError::Io`] when `reader` fails, or [`CarmenError::BadLine`] (named `name`) with the line number of the
/// first `FLASER` line that does not parse ([`LineError`]).
pub fn read_scans(reader: impl Read, name: &str) -> Result<Vec<Scan>, CarmenError> {
    CarmenReader::new(BufReader::new(reader), name).collect()
}

fn parse_flaser(line: &str) -> Result<Scan, LineError> {
    let mut fields = line.split_ascii_whitespace().skip(1);
    let count_text = fields.next().ok_or_else(|| LineError::MissingField("n".into()))?;
    let n: usize = match count_text.parse() {
        Ok(n) if n > 0 => n,
        _ => return Err(LineError::BadBeamCount(count_text.into())),
    };
    let mut number = |name: &dyn Fn() -> String| -> Result<f64, LineError> {
        let text = fields.next().ok_or_else(|| LineError::MissingField(name()))?;
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(LineError::BadNumber { field: name(), text: text.into() }),
        }
    };
    let ranges = (1..=n).map(|i| number(&|| format!("r_{i}"))).collect::<Result<Vec<f64>, _>>()?;
    let x = number(&|| "x".into())?;
    let y = number(&|| "y".into())?;
    let theta = number(&|| "theta".into())?;
    for name in ["odom_x", "odom_y", "odom_theta"] {
        number(&|| name.into())?;
    }
    // The timestamps are informative only; old logs may lack them.
    let timestamp = number(&|| "ipc_timestamp".into()).unwrap_or(f64::NAN);
    let (start_angle, angle_step) = beam_layout(n);
    Ok(Scan { pose: Pose { x, y, theta }, start_angle, angle_step, ranges, timestamp, line: 0 })
}

/// Writes `scans` as a CARMEN log that [`read_scans`] reads back exactly:
/// one `FLASER` line per scan (its pose as both the corrected and the
/// odometry pose), preceded by a `TRUEPOS` line with the true pose where
/// `true_poses` has one (CARMEN's simulator message; readers that do not know
/// it skip it). Numbers are written in Rust's shortest round-trip form.
/// Scans must use the FLASER beam layout of their beam count ([`beam_layout`]).
///
/// # Errors
/// An [`io::Error`] when a scan's beams are not the [`beam_layout`] of its beam count, or writing to `out` fails.
pub fn write_log(out: &mut impl Write, scans: &[Scan], true_poses: &[Pose], source: &str) -> io::Result<()> {
    writeln!(out, "# CARMEN log written by gridlore: {source}")?;
    writeln!(out, "# FLASER num_readings [range_readings] x y theta odom_x odom_y odom_theta ipc_timestamp ipc_hostname logger_timestamp")?;
    writeln!(
        out,
        "# TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta ipc_timestamp ipc_hostname logger_timestamp"
    )?;
    for (k, scan) in scans.iter().enumerate() {
        let (start, step) = beam_layout(scan.ranges.len());
        if (start, step) != (scan.start_angle, scan.angle_step) {
            return Err(io::Error::other(format!(
                "scan {k}: its beams ({} from {:.2}°, {:.3}° apart) are not the FLASER layout of {} readings",
                scan.ranges.len(),
                scan.start_angle.to_degrees(),
                scan.angle_step.to_degrees(),
                scan.ranges.len()
            )));
        }
        let ts = if scan.timestamp.is_finite() { scan.timestamp } else { k as f64 };
        let Pose { x, y, theta } = scan.pose;
        if let Some(t) = true_poses.get(k) {
            writeln!(out, "TRUEPOS {} {} {} {x} {y} {theta} {ts} gridlore {ts}", t.x, t.y, t.theta)?;
        }
        write!(out, "FLASER {}", scan.ranges.len())?;
        for r in &scan.ranges {
            write!(out, " {r}")?;
        }
        writeln!(out, " {x} {y} {theta} {x} {y} {theta} {ts} gridlore {ts}")?;
    }
    Ok(())
}
