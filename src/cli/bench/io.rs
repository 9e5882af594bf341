//! `gridlore bench io`: throughput of the mass map pipeline in cells per
//! second, with a plain sequential read of the same `.npy` file (bytes into a
//! buffer, no parsing) as the baseline. The files are written just before they
//! are read, so both reads come from the page cache: the ratio measures the
//! parsing and validation overhead, not the disk.

use crate::cli::outputs::outln;
use crate::cli::outputs::progress;
use gridlore::format;
use gridlore::format::output::ScratchDir;
use gridlore::generate::rng::splitmix64;
use gridlore::map::{categorize, Fusion, Grid, Mass, MassMap};
use miette::{Context, IntoDiagnostic};
use rayon::prelude::*;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(clap::Args)]
pub struct Args {
    /// Side of the square map in cells (10000 means 3.2 GB per map file).
    #[arg(long, default_value_t = 4000, value_parser = clap::value_parser!(u32).range(1..=30_000))]
    size: u32,
    /// Repetitions; medians are reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    runs: u32,
    /// Folder for the temporary files (default: the system's temp folder).
    #[arg(long)]
    dir: Option<PathBuf>,
}

const STEPS: [&str; 5] = ["plain read", "load", "fuse", "categorize", "write"];

pub fn run(args: Args) -> miette::Result<()> {
    let base = args.dir.clone().unwrap_or_else(std::env::temp_dir);
    // Removed however the run ends: returned errors, panics (unwinding) and signals.
    let dir = ScratchDir::new_in(&base, "gridlore-bench")
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot create a folder in `{}`", base.display()))?;
    let (a, b, out) = (dir.path().join("a.npy"), dir.path().join("b.npy"), dir.path().join("fused.npy"));
    let n = args.size as u64 * args.size as u64;
    let bar = progress("generating two mass maps".into());
    format::write_mass(&a, &generated(args.size, 1), None)?;
    format::write_mass(&b, &generated(args.size, 2), None)?;
    bar.finish_and_clear();

    let mut times: Vec<[Duration; 5]> = Vec::new();
    for run in 1..=args.runs {
        let bar = progress(format!("run {run} of {}", args.runs));
        let raw = timed(|| plain_read(&a).and_then(|_| plain_read(&b)).map(|_| ()))?;
        let (load, (ma, mb)) =
            timed_value(|| Ok::<_, miette::Report>((format::read_mass(&a)?, format::read_mass(&b)?)))?;
        let (fuse, fused) = timed_value(|| {
            let mut f = Fusion::new();
            f.add(&a, ma)?;
            f.add(&b, mb)?;
            Ok::<_, miette::Report>(f.finish())
        })?;
        let Some(fused) = fused else { break };
        let (cat, categorical) = timed_value(|| Ok::<_, miette::Report>(categorize(&fused)))?;
        std::hint::black_box(&categorical);
        let write = timed(|| Ok::<_, miette::Report>(format::write_mass(&out, &fused, None)?))?;
        bar.finish_and_clear();
        // Both reads cover two maps; fusing combines one pair.
        times.push([raw / 2, load / 2, fuse, cat, write]);
    }
    report(&args, n, &times)
}

fn report(args: &Args, cells: u64, times: &[[Duration; 5]]) -> miette::Result<()> {
    let gb = cells as f64 * 32.0 / 1e9;
    outln!(
        "bench io: {s} × {s} = {cells} cells, {gb:.2} GB per map file, {} threads, median of {} runs",
        rayon::current_num_threads(),
        times.len(),
        s = args.size
    )?;
    outln!("{:<12} {:>10} {:>16}", "step", "seconds", "cells/s")?;
    let mut medians = [0.0f64; 5];
    for (i, step) in STEPS.iter().enumerate() {
        let mut t: Vec<f64> = times.iter().map(|r| r[i].as_secs_f64()).collect();
        t.sort_by(f64::total_cmp);
        medians[i] = t[t.len() / 2];
        outln!("{step:<12} {:>10.3} {:>16.0}", medians[i], cells as f64 / medians[i].max(1e-12))?;
    }
    outln!(
        "load takes {:.2}× the time of a plain read of the same file ({:.2} GB/s plain, {:.2} GB/s load)",
        medians[1] / medians[0].max(1e-12),
        gb / medians[0].max(1e-12),
        gb / medians[1].max(1e-12)
    )
}

fn timed<E>(f: impl FnOnce() -> Result<(), E>) -> Result<Duration, E> {
    let start = Instant::now();
    f()?;
    Ok(start.elapsed())
}

fn timed_value<T, E>(f: impl FnOnce() -> Result<T, E>) -> Result<(Duration, T), E> {
    let start = Instant::now();
    let v = f()?;
    Ok((start.elapsed(), v))
}

/// Reads the file's bytes through one buffer, without looking at them.
fn plain_read(path: &Path) -> miette::Result<u64> {
    let mut file = std::fs::File::open(path).into_diagnostic()?;
    let mut buf = vec![0u8; 8 << 20];
    let mut total = 0u64;
    loop {
        let k = file.read(&mut buf).into_diagnostic()?;
        if k == 0 {
            return Ok(std::hint::black_box(total));
        }
        total += k as u64;
    }
}

/// A reproducible map of valid random masses (splitmix64 per cell).
fn generated(size: u32, seed: u64) -> MassMap {
    let n = size as usize * size as usize;
    let cells: Vec<Mass> = (0..n as u64)
        .into_par_iter()
        .map(|i| {
            let mut state = i.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ seed.wrapping_mul(0xD1B5_4A32_D192_ED03);
            let mut w = [0.0f64; 4];
            for v in &mut w {
                *v = (splitmix64(&mut state) >> 11) as f64 / (1u64 << 53) as f64 + 1e-3;
            }
            let sum: f64 = w.iter().sum();
            Mass(w.map(|v| v / sum))
        })
        .collect();
    Grid::from_cells(size, size, cells).unwrap_or_else(|| Grid::filled(size, size, Mass::VACUOUS))
}
