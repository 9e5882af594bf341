//! `gridlore generate --size 20000x20000 -o office.npy`: a synthetic office map
//! of any size with realistic uncertainty (and its ground truth), for scale tests.

use super::memory::MemoryArgs;
use super::outputs::{ensure_outputs, outln, print_warnings};
use super::sensor_args::fractions_line;
use gridlore::format::npy::NpyMassesWriter;
use gridlore::format::{self, output, Format};
use gridlore::generate::synth::{office, Uncertainty};
use gridlore::map::{CategoricalMap, Mass, Rect};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// The map's size in cells, WIDTHxHEIGHT (`20000x20000`), or one number for a square.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: (u32, u32),
    /// Seed of the building's layout and of its uncertainty: the same seed and size give the same map.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The uncertainty put into the truth: `intel` (as the Intel map: 25 % of the cells in unexplored rooms Θ,
    /// 10 % ∅ next to walls, 3 % scattered Θ), `none` (the truth itself), or the three shares
    /// `UNEXPLORED,CONFLICT,SCATTERED` as fractions of all cells (`0.25,0.1,0.03`).
    #[arg(long, value_name = "SHARES", default_value = "intel", value_parser = parse_uncertainty)]
    uncertainty: Shares,
    /// The fused map (format by extension: .map, .png, .yaml, .npy; `npy:-` for standard output). A `.npy`
    /// holds uint8 state codes, 1 byte a cell (SEMANTICS §2.6), unless --masses.
    #[arg(short, long)]
    output: PathBuf,
    /// Also write the ground truth (rooms, walls and doors; e and o only) here, in the same way.
    #[arg(long, value_name = "FILE")]
    truth: Option<PathBuf>,
    /// Write `.npy` outputs as one-hot float64 masses of shape (h, w, 4), 32 bytes a cell, as other
    /// commands write a categorical map to `.npy`, instead of state codes.
    #[arg(long)]
    masses: bool,
    #[command(flatten)]
    memory: MemoryArgs,
}

/// The `--uncertainty` value.
#[derive(Clone, Copy, Debug)]
struct Shares(Uncertainty);

/// What the generator holds per cell: the truth and the fused map (1 byte each), and
/// the index (8 bytes) of every cell next to a wall, which a large office has about a third of.
const BYTES_PER_CELL: u64 = 5;

pub fn run(args: Args) -> miette::Result<()> {
    let (width, height) = args.size;
    let outputs: Vec<&Path> = std::iter::once(args.output.as_path()).chain(args.truth.as_deref()).collect();
    for out in &outputs {
        Format::of(out)?;
    }
    ensure_outputs(&outputs, &[])?;
    let cells = u64::from(width) * u64::from(height);
    let streamed_masses = outputs.iter().any(|out| one_hot_in_memory(out, args.masses));
    let per_cell = BYTES_PER_CELL + if streamed_masses { 32 } else { 0 };
    let needed = cells.saturating_mul(per_cell);
    let limit = args.memory.limit();
    if needed > limit {
        miette::bail!(
            "a {width} × {height} map needs about {} to generate ({per_cell} bytes a cell), more than the {} allowed (--max-memory)",
            bytesize::ByteSize(needed),
            bytesize::ByteSize(limit)
        );
    }
    let t = Instant::now();
    let bar = super::progress::spinner("{spinner} {msg} {elapsed}")
        .with_message(format!("generating a {width} × {height} office"));
    let map = office(width, height, args.seed, args.uncertainty.0);
    bar.finish_and_clear();
    let generated = t.elapsed().as_secs_f64();
    let t = Instant::now();
    write(&args.output, &map.fused, args.masses)?;
    if let Some(truth) = &args.truth {
        write(truth, &map.truth, args.masses)?;
    }
    let written = t.elapsed().as_secs_f64();
    outln!(
        "{width} × {height} office, seed {}: {} (generated in {generated:.1} s, written in {written:.1} s)",
        args.seed,
        fractions_line(&map.fused.fractions())
    )?;
    for out in outputs {
        outln!("wrote {}", out.display())?;
    }
    Ok(())
}

/// Writes a generated map; a `.npy` as state codes unless `masses`.
fn write(path: &Path, map: &CategoricalMap, masses: bool) -> miette::Result<()> {
    let bar = super::progress::spinner("{spinner} {msg} {elapsed}").with_message(format!("writing {}", path.display()));
    let npy = Format::of(path)? == Format::Npy;
    let result = if npy && !masses {
        format::npy::write_codes(format::destination(path), map, None).map(|()| Vec::new())
    } else if npy && !one_hot_in_memory(path, masses) {
        write_one_hot(path, map).map(|()| Vec::new())
    } else {
        format::write_categorical(path, map, None)
    };
    bar.finish_and_clear();
    print_warnings(&result?);
    Ok(())
}

/// Whether writing `path` needs the whole map as masses in memory (32 bytes a cell): one-hot
/// masses to a stream, which cannot be written a band of rows at a time.
fn one_hot_in_memory(path: &Path, masses: bool) -> bool {
    masses && matches!(Format::of(path), Ok(Format::Npy)) && output::is_stream(format::destination(path))
}

/// One-hot masses written a band of rows at a time, so that they never take 32 bytes a cell in memory.
fn write_one_hot(path: &Path, map: &CategoricalMap) -> Result<(), format::FormatError> {
    let (w, h) = (map.width(), map.height());
    let writer = NpyMassesWriter::create(path, w, h)?;
    let rows = (BAND_BYTES / (u64::from(w) * 32)).clamp(1, u64::from(h)) as u32;
    for y0 in (0..h).step_by(rows as usize) {
        let band = Rect { x0: 0, y0, w, h: rows.min(h - y0) };
        writer.put(band, &map.crop(band).map(|s| Mass::categorical(*s)))?;
    }
    writer.finish(None)
}

/// The masses of a band of rows written at once, about.
const BAND_BYTES: u64 = 8 << 20;

/// `20000x20000` (also `×` or `X`), or `500` for 500 × 500; both sides at least 1.
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let side = |s: &str| match s.trim().parse::<u32>() {
        Ok(0) => Err(format!("`{text}`: a map has at least one cell on each side")),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("`{text}` is not a size WIDTHxHEIGHT such as `20000x20000`")),
    };
    match text.split_once(['x', 'X', '×']) {
        Some((w, h)) => Ok((side(w)?, side(h)?)),
        None => side(text).map(|n| (n, n)),
    }
}

/// `intel`, `none` or `UNEXPLORED,CONFLICT,SCATTERED` (fractions from 0 to 1).
fn parse_uncertainty(text: &str) -> Result<Shares, String> {
    match text.trim().to_ascii_lowercase().as_str() {
        "intel" => return Ok(Shares(Uncertainty::INTEL_LIKE)),
        "none" => return Ok(Shares(Uncertainty { unexplored: 0.0, conflict: 0.0, scattered: 0.0 })),
        _ => {}
    }
    let shares: Vec<f64> =
        text.split(',').map(|s| s.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| {
            format!("`{text}` is neither `intel`, `none` nor three fractions UNEXPLORED,CONFLICT,SCATTERED")
        })?;
    let [unexplored, conflict, scattered] = shares[..] else {
        return Err(format!("`{text}`: give three fractions UNEXPLORED,CONFLICT,SCATTERED"));
    };
    if shares.iter().any(|s| !(0.0..=1.0).contains(s)) {
        return Err(format!("`{text}`: each share is a fraction from 0 to 1"));
    }
    Ok(Shares(Uncertainty { unexplored, conflict, scattered }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_shares() {
        assert_eq!(parse_size("20000x20000"), Ok((20_000, 20_000)));
        assert_eq!(parse_size("30×20"), Ok((30, 20)));
        assert_eq!(parse_size("64"), Ok((64, 64)));
        assert!(parse_size("0x5").is_err());
        assert!(parse_size("5x").is_err());
        assert!(parse_size("99999999999x2").is_err());
        let s = parse_uncertainty("0.2, 0.05,0").expect("three shares").0;
        assert_eq!((s.unexplored, s.conflict, s.scattered), (0.2, 0.05, 0.0));
        assert_eq!(parse_uncertainty("none").expect("none").0.conflict, 0.0);
        assert!(parse_uncertainty("0.2,0.1").is_err());
        assert!(parse_uncertainty("0.2,0.1,1.5").is_err());
        assert!(parse_uncertainty("NaN,0,0").is_err());
        assert!(parse_uncertainty("intelish").is_err());
    }
}
