//! `gridlore bench basic`: the paper's Table 2 on the basic office structures.
//!
//! BK runs the built-in office rules with a wall window of half the grid width,
//! rounded up (8 cells on the 15-cell grids), see [`basic::default_wall_len`].

use super::solver;
use crate::cli::mapfile;
use crate::cli::outputs::{errln, out};
use gridlore::eval::{artifacts, basic, bench, table, uncertainty, Baseline, Method};
use gridlore::map::CategoricalMap;
use miette::{miette, IntoDiagnostic, WrapErr};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// Seeded repetitions per structure and level.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    seeds: u32,
    /// Folder for the table, JSON, maps, picture sheets and the plot.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Rule parameter override for BK, `name=value` (repeatable); applied after the
    /// bench's default `wall_len` = half the grid width, rounded up (8 on 15 × 15).
    #[arg(long = "set", value_name = "K=V", value_parser = super::parse_override)]
    set: Vec<(String, String)>,
    /// Use the `.map` ground truths in this folder instead of the built-in structures.
    #[arg(long)]
    truth_dir: Option<PathBuf>,
}

/// BK's parameters: the bench's default, then the user's overrides (later wins).
fn bk_overrides(wall_len: u32, user: &[(String, String)]) -> Vec<(String, String)> {
    let mut all = vec![("wall_len".to_owned(), wall_len.to_string())];
    all.extend_from_slice(user);
    all
}

/// The methods compared, in table order. Adding one is one line here.
fn methods(overrides: &[(String, String)]) -> miette::Result<Vec<Box<dyn Method>>> {
    Ok(vec![Box::new(Baseline), solver::bk("BK", overrides)?])
}

/// The line under the table that says how BK was configured.
fn configuration(wall_len: u32, overrides: &[(String, String)]) -> String {
    // The effective values: a later override of a name replaces the earlier one.
    let mut effective: Vec<(&str, &str)> = Vec::new();
    for (k, v) in overrides {
        match effective.iter_mut().find(|(name, _)| name == k) {
            Some(slot) => slot.1 = v,
            None => effective.push((k, v)),
        }
    }
    let set: Vec<String> = effective.iter().map(|(k, v)| format!("{k}={v}")).collect();
    format!(
        "BK: the built-in office rules with {} (default wall_len {wall_len}: half the grid width, rounded up).\n",
        set.join(", ")
    )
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
    let truths = match &args.truth_dir {
        Some(dir) => read_truths(dir)?,
        None => basic::structures().into_iter().map(|s| (s.name.to_owned(), s.truth)).collect(),
    };
    let wall_len = basic::default_wall_len(&truths);
    let overrides = bk_overrides(wall_len, &args.set);
    let methods = methods(&overrides)?;
    let method_refs: Vec<&dyn Method> = methods.iter().map(|m| m.as_ref()).collect();

    let base = uncertainty::Params::with_fraction(0.0);
    let cases = bench::cases(&truths, &uncertainty::LEVELS, args.seeds, &base);
    let bar = crate::cli::progress::bar(cases.len() as u64, "{bar:40} {pos}/{len} maps {elapsed}");
    let results = bench::run(cases, &method_refs, || bar.inc(1))?;
    bar.finish_and_clear();

    let rows = bench::summarise(&results);
    let reset = results.iter().flat_map(|r| &r.runs).all(|r| r.memory.reset);
    let text = format!(
        "{}\nMeans over the structures, each counting once:\n\n{}\n{}{}",
        table::markdown(&rows),
        table::means_markdown(&bench::means(&rows)),
        table::legend(args.seeds, reset, process_peak(&rows)),
        configuration(wall_len, &overrides)
    );
    out!("{text}")?;
    if let Some(dir) = &args.out {
        let written = artifacts::write_all(dir, &results, &rows, &text)?;
        errln!("wrote {} files to `{}`", written.len(), dir.display());
    }
    Ok(())
}
