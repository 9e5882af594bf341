//! What `bench office` and `bench intel` share: the baseline and the rule
//! configurations on one map, the table on stdout, the files in `--out`.

use super::solver;
use crate::cli::outputs::{errln, out};
use gridlore::eval::Method;
use gridlore::experiments::artifacts::{self, Experiment};
use gridlore::experiments::{run_methods, table, Config};
use gridlore::map::CategoricalMap;
use indicatif::ProgressBar;
use std::path::Path;

/// One real-map benchmark, ready to run.
pub struct Bench<'a> {
    pub name: &'a str,
    pub input: &'a CategoricalMap,
    pub truth: &'a CategoricalMap,
    pub configs: Vec<Config>,
    /// Extra `--set` overrides, applied after each configuration's own.
    pub extra: &'a [(String, String)],
    /// Lines printed under the table (input fractions, provenance).
    pub notes: Vec<String>,
    pub sheet_methods: &'a [&'a str],
}

/// A bar over the methods on stderr (hidden when stderr is not a terminal).
fn bar(len: usize) -> ProgressBar {
    crate::cli::progress::bar(len as u64, "{bar:30} {pos}/{len} runs, now {msg} {elapsed}")
}

/// Runs the baseline and every configuration, prints the table and its notes,
/// and writes the files into `out` when given.
/// `inputs` are the files the benchmark read; none of them is overwritten.
pub fn run(bench: Bench, out: Option<&Path>, inputs: &[&Path]) -> miette::Result<()> {
    if let Some(dir) = out {
        let names = std::iter::once("BL").chain(bench.configs.iter().map(|c| c.name.as_str()));
        for file in artifacts::planned_files(dir, names) {
            if gridlore::format::output::is_same_file(&file, inputs) {
                return Err(miette::miette!(
                    help = "choose another folder with `--out`",
                    "refusing to overwrite the input `{}`",
                    file.display()
                ));
            }
        }
    }
    // Each run in its own child process: its time and peak memory are its own.
    let mut methods: Vec<Box<dyn Method>> = vec![solver::isolated("BL", None)?];
    for c in &bench.configs {
        let mut overrides = c.overrides();
        overrides.extend_from_slice(bench.extra);
        methods.push(solver::isolated(&c.name, Some(&overrides))?);
    }
    let refs: Vec<&dyn Method> = methods.iter().map(|m| m.as_ref()).collect();
    let progress = bar(refs.len());
    let runs = run_methods(bench.input, bench.truth, &refs, |name| {
        progress.set_message(name.to_owned());
        progress.inc(1);
    })?;
    progress.finish_and_clear();

    let mut text = table::markdown(&runs);
    text.push('\n');
    for note in &bench.notes {
        text.push_str(note);
        text.push('\n');
    }
    text.push_str(&table::legend(&bench.configs, bench.input.width(), &runs));
    if !bench.extra.is_empty() {
        let set: Vec<String> = bench.extra.iter().map(|(k, v)| format!("{k}={v}")).collect();
        text.push_str(&format!("Every configuration also sets {}.\n", set.join(", ")));
    }
    out!("{text}")?;
    if let Some(dir) = out {
        let ex = Experiment {
            name: bench.name,
            input: bench.input,
            truth: bench.truth,
            configs: &bench.configs,
            runs: &runs,
            table_text: &text,
            sheet_methods: bench.sheet_methods,
        };
        let written = artifacts::write_all(dir, &ex)?;
        errln!("wrote {} files to `{}`", written.len(), dir.display());
    }
    Ok(())
}
