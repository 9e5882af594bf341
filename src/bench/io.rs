//! Map I/O throughput (`gridlore bench io`): the mass map pipeline in cells per
//! second, with a plain sequential read of the same `.npy` file (bytes into a
//! buffer, no parsing) as the baseline. The files are written just before they
//! are read, so both reads come from the page cache: the ratio measures the
//! parsing and validation overhead, not the disk.

use super::markdown::median;
use crate::format::{self, FormatError};
use crate::generate::synth::random_masses;
use crate::map::{categorize, Fusion, ShapeMismatch};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The measured steps, in order.
pub const STEPS: [&str; 5] = ["plain read", "load", "fuse", "categorize", "write"];

/// A step failed.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum IoBenchError {
    /// A generated map cannot be written or read back: e.g. the folder is full or not writable.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Format(#[from] FormatError),
    /// The plain read of a generated file failed (the folder was removed meanwhile).
    #[error("cannot read `{}`", path.display())]
    #[diagnostic(code(gridlore::bench::read))]
    Read {
        /// The generated file (`a.npy` or `b.npy`).
        path: PathBuf,
        /// The error of opening or reading it.
        #[source]
        source: std::io::Error,
    },
    /// The two generated maps differ in size (cannot happen unless the files changed meanwhile).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Fuse(#[from] ShapeMismatch),
}

/// The two generated inputs and the fused output, in a folder the caller owns.
pub struct Files {
    /// Side of both square maps, in cells.
    pub size: u32,
    /// The first generated mass map, `a.npy` (seed 1).
    pub a: PathBuf,
    /// The second one, `b.npy` (seed 2).
    pub b: PathBuf,
    /// Where the fused map is written: `fused.npy`.
    pub out: PathBuf,
}

/// Writes two `size` × `size` random mass maps into `dir`.
///
/// # Errors
/// A file cannot be written.
pub fn prepare(dir: &Path, size: u32) -> Result<Files, IoBenchError> {
    let files = Files { size, a: dir.join("a.npy"), b: dir.join("b.npy"), out: dir.join("fused.npy") };
    format::write_mass(&files.a, &random_masses(size, 1), None)?;
    format::write_mass(&files.b, &random_masses(size, 2), None)?;
    Ok(files)
}

fn timed<T, E>(f: impl FnOnce() -> Result<T, E>) -> Result<(Duration, T), E> {
    let start = Instant::now();
    let v = f()?;
    Ok((start.elapsed(), v))
}

/// Reads the file's bytes through one buffer, without looking at them.
fn plain_read(path: &Path) -> Result<u64, IoBenchError> {
    let read = |source| IoBenchError::Read { path: path.to_owned(), source };
    let mut file = std::fs::File::open(path).map_err(read)?;
    let mut buf = vec![0u8; 8 << 20];
    let mut total = 0u64;
    loop {
        let k = file.read(&mut buf).map_err(read)?;
        if k == 0 {
            return Ok(std::hint::black_box(total));
        }
        total += k as u64;
    }
}

/// One run: the time of each of [`STEPS`] (the reads per map, so halved over the two).
///
/// # Errors
/// A file does not read or write.
pub fn run_once(files: &Files) -> Result<[Duration; 5], IoBenchError> {
    let (raw, _) = timed(|| plain_read(&files.a).and_then(|_| plain_read(&files.b)))?;
    let (load, (ma, mb)) =
        timed(|| Ok::<_, IoBenchError>((format::read_mass(&files.a)?, format::read_mass(&files.b)?)))?;
    let (fuse, fused) = timed(|| {
        let mut f = Fusion::new();
        f.add(&files.a, ma)?;
        f.add(&files.b, mb)?;
        Ok::<_, IoBenchError>(f.finish())
    })?;
    // Two maps were added, so there is a result.
    let fused = fused.unwrap_or_else(|| crate::map::Grid::filled(files.size, files.size, crate::map::Mass::VACUOUS));
    let (cat, categorical) = timed(|| Ok::<_, IoBenchError>(categorize(&fused)))?;
    std::hint::black_box(&categorical);
    let (write, ()) = timed(|| Ok::<_, IoBenchError>(format::write_mass(&files.out, &fused, None)?))?;
    Ok([raw / 2, load / 2, fuse, cat, write])
}

/// The report: medians of every step in seconds and cells per second, and
/// the load's overhead over a plain read.
pub fn report(size: u32, threads: usize, times: &[[Duration; 5]]) -> String {
    let cells = u64::from(size) * u64::from(size);
    let gb = cells as f64 * 32.0 / 1e9;
    let mut s = format!(
        "bench io: {size} × {size} = {cells} cells, {gb:.2} GB per map file, {threads} threads, median of {} runs\n",
        times.len()
    );
    s.push_str(&format!("{:<12} {:>10} {:>16}\n", "step", "seconds", "cells/s"));
    let mut medians = [0.0f64; 5];
    for (i, step) in STEPS.iter().enumerate() {
        medians[i] = median(times.iter().map(|r| r[i].as_secs_f64()).collect());
        s.push_str(&format!("{step:<12} {:>10.3} {:>16.0}\n", medians[i], cells as f64 / medians[i].max(1e-12)));
    }
    s.push_str(&format!(
        "load takes {:.2}× the time of a plain read of the same file ({:.2} GB/s plain, {:.2} GB/s load)\n",
        medians[1] / medians[0].max(1e-12),
        gb / medians[0].max(1e-12),
        gb / medians[1].max(1e-12)
    ));
    s
}
