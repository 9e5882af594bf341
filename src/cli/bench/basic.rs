//! `gridlore bench basic`: the paper's Table 2 on the basic office structures.

use crate::cli::mapfile;
use gridlore::eval::{artifacts, basic, bench, table, uncertainty, Baseline, Method};
use gridlore::map::CategoricalMap;
use indicatif::{ProgressBar, ProgressStyle};
use miette::{miette, IntoDiagnostic, WrapErr};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// Seeded repetitions per structure and level.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    seeds: u32,
    /// Folder for the table, JSON, maps, picture sheets and the plot.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Rule parameter override for the solver method, `name=value` (repeatable).
    #[arg(long = "set", value_name = "K=V")]
    set: Vec<String>,
    /// Use the `.map` ground truths in this folder instead of the built-in structures.
    #[arg(long)]
    truth_dir: Option<PathBuf>,
}

/// The methods compared, in table order. Adding one is one line here.
fn methods(overrides: &[(String, String)]) -> Vec<Box<dyn Method>> {
    // The solver method (BK) is pushed here once `gridlore::solve` is on main;
    // it is the only user of `overrides`.
    let _ = overrides;
    vec![Box::new(Baseline)]
}

fn parse_overrides(set: &[String]) -> miette::Result<Vec<(String, String)>> {
    set.iter()
        .map(|s| match s.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_owned(), v.trim().to_owned())),
            _ => Err(miette!(help = "write it as `name=value`, e.g. `--set wall_len=5`", "malformed `--set {s}`")),
        })
        .collect()
}

/// The `.map` files of `dir`, sorted by name, as (file stem, map).
fn read_truths(dir: &Path) -> miette::Result<Vec<(String, CategoricalMap)>> {
    let entries = std::fs::read_dir(dir)
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot read the folder `{}`", dir.display()))?;
    let mut paths = Vec::new();
    for entry in entries {
        let path = entry.into_diagnostic()?.path();
        if path.extension().is_some_and(|e| e == "map") {
            paths.push(path);
        }
    }
    paths.sort();
    if paths.is_empty() {
        return Err(miette!(
            help = "ground truths are text maps: `.` empty, `#` occupied",
            "no `.map` files in `{}`",
            dir.display()
        ));
    }
    paths
        .iter()
        .map(|p| {
            let name = p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            Ok((name, mapfile::read(p)?))
        })
        .collect()
}

/// Mean over the table rows of the process's peak RSS during a run.
fn process_peak(rows: &[bench::Row]) -> Option<f64> {
    let peaks: Vec<f64> = rows.iter().filter_map(|r| r.peak_rss).collect();
    (!peaks.is_empty()).then(|| peaks.iter().sum::<f64>() / peaks.len() as f64)
}

pub fn run(args: Args) -> miette::Result<()> {
    let overrides = parse_overrides(&args.set)?;
    let truths = match &args.truth_dir {
        Some(dir) => read_truths(dir)?,
        None => basic::structures().into_iter().map(|s| (s.name.to_owned(), s.truth)).collect(),
    };
    let methods = methods(&overrides);
    if methods.iter().all(|m| m.name() != "BK") {
        eprintln!("note: the MaxSAT method (BK) is not built in yet; running the baseline (BL) only");
        if !overrides.is_empty() {
            eprintln!("note: `--set` only affects BK and is ignored");
        }
    }
    let method_refs: Vec<&dyn Method> = methods.iter().map(|m| m.as_ref()).collect();

    let base = uncertainty::Params::with_fraction(0.0);
    let cases = bench::cases(&truths, &uncertainty::LEVELS, args.seeds, &base);
    let bar =
        if std::io::stderr().is_terminal() { ProgressBar::new(cases.len() as u64) } else { ProgressBar::hidden() };
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} maps {elapsed}") {
        bar.set_style(style);
    }
    let results = bench::run(cases, &method_refs, || bar.inc(1))?;
    bar.finish_and_clear();

    let rows = bench::summarise(&results);
    let reset = results.iter().flat_map(|r| &r.runs).all(|r| r.memory.reset);
    let text = format!("{}\n{}", table::markdown(&rows), table::legend(args.seeds, reset, process_peak(&rows)));
    print!("{text}");
    if let Some(dir) = &args.out {
        let written = artifacts::write_all(dir, &results, &rows, &text)?;
        eprintln!("wrote {} files to `{}`", written.len(), dir.display());
    }
    Ok(())
}
