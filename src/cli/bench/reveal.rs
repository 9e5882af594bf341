//! `gridlore bench reveal LOG...`: rule programs and filters judged by what the
//! scans a thinned log omits reveal ([`gridlore::bench::reveal`], SEMANTICS §9).

use crate::cli::map_log::GridArgs;
use crate::cli::memory::MemoryArgs;
use crate::cli::outputs::{errln, out};
use crate::cli::program::{names, roots, warn};
use crate::cli::sensor_args::{scan_progress, SensorArgs};
use gridlore::bench::data;
use gridlore::bench::reveal::{self, case::log_name, map_case, LogCase, RevealMethod};
use gridlore::check;
use gridlore::format::output::is_same_file;
use gridlore::mapping::Thinning;
use miette::{miette, IntoDiagnostic};
use std::path::{Path, PathBuf};

/// The logs of `data/logs` used when none is given.
const DEFAULT_LOGS: [&str; 3] =
    ["logs/intel.gfs.log", "logs/aces-corrected.log.gz", "logs/freiburg-101-corrected.log.gz"];

/// The programs compared when no `--rules` is given, besides the built-in office rules.
pub const DEFAULT_PROGRAMS: [(&str, &str); 2] = [
    ("office-evidence", include_str!("../../../rules/office-evidence.rules")),
    ("scans", include_str!("../../../rules/scans.rules")),
];

#[derive(clap::Args)]
pub struct Args {
    /// CARMEN logs with corrected poses, or bags with LaserScan and TF messages (default: the three logs of
    /// `data/logs`).
    logs: Vec<PathBuf>,
    #[command(flatten)]
    bag: crate::cli::map_log::BagArgs,
    #[command(flatten)]
    thin: ThinArgs,
    /// A rules program to compare (repeatable; each file is one program). Default: the built-in office rules,
    /// rules/office-evidence.rules and rules/scans.rules. Both filters are always compared.
    #[arg(long, value_name = "FILE")]
    rules: Vec<PathBuf>,
    /// Folder for report.md, reveal.json and per log the thinned, full, derived and error pictures.
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print the summary as JSON instead of the Markdown report.
    #[arg(long)]
    json: bool,
    /// Threads for mapping and derivations (0: one per core); the result does not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Pixels per cell in the pictures.
    #[arg(long, default_value_t = 1)]
    scale: u32,
    #[command(flatten)]
    grid: GridArgs,
    #[command(flatten)]
    sensor: SensorArgs,
    #[command(flatten)]
    memory: MemoryArgs,
}

/// Which part of each log the thinned map keeps.
#[derive(clap::Args)]
#[group(multiple = false)]
pub struct ThinArgs {
    /// Keep every k-th scan, written `1/k` (default `1/4`).
    #[arg(long, value_name = "1/K", value_parser = parse_every)]
    keep: Option<usize>,
    /// Keep the first fraction of the scans (`0.5`: the first half).
    #[arg(long, value_name = "FRACTION", value_parser = parse_fraction)]
    first: Option<f64>,
    /// Keep every k-th beam of every scan, written `1/k`.
    #[arg(long, value_name = "1/K", value_parser = parse_every)]
    beams: Option<usize>,
}

impl ThinArgs {
    pub fn thinning(&self) -> Thinning {
        match (self.keep, self.first, self.beams) {
            (_, Some(f), _) => Thinning::First(f),
            (_, _, Some(k)) => Thinning::Beams(k),
            (k, _, _) => Thinning::Keep(k.unwrap_or(4)),
        }
    }
}

/// `1/4` (or `4`) → 4; at least 1.
pub fn parse_every(text: &str) -> Result<usize, String> {
    let k = text.trim().strip_prefix("1/").unwrap_or(text.trim());
    match k.parse::<usize>() {
        Ok(k) if k >= 1 => Ok(k),
        _ => Err(format!("`{text}` is not `1/K` with a whole K ≥ 1 (e.g. `1/4`: every 4th)")),
    }
}

/// A fraction in (0, 1].
pub fn parse_fraction(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(f) if f > 0.0 && f <= 1.0 => Ok(f),
        _ => Err(format!("`{text}` is not a fraction in (0, 1] (e.g. `0.5`: the first half)")),
    }
}

/// The logs given, or the three of `data/logs`.
pub fn logs_or_default(logs: Vec<PathBuf>) -> miette::Result<Vec<PathBuf>> {
    if !logs.is_empty() {
        return Ok(logs);
    }
    DEFAULT_LOGS.iter().map(|rel| data::resolve(None, rel, "laser log", "LOG").map_err(Into::into)).collect()
}

/// The programs of `--rules` (each file one program, named by its stem), or the defaults.
pub fn programs(rules: &[PathBuf]) -> miette::Result<Vec<RevealMethod>> {
    let mut loaded = Vec::new();
    if rules.is_empty() {
        loaded.push(("office".to_owned(), roots(&[])?));
        for (name, text) in DEFAULT_PROGRAMS {
            loaded.push((name.to_owned(), vec![check::Root::text(format!("{name}.rules"), text)]));
        }
    } else {
        for path in rules {
            let name = path.file_stem().map_or_else(
                || names(&roots(std::slice::from_ref(path)).unwrap_or_default()),
                |s| s.to_string_lossy().into_owned(),
            );
            loaded.push((name, roots(std::slice::from_ref(path))?));
        }
    }
    let mut methods = vec![RevealMethod::Baseline, RevealMethod::LargerMass];
    for (name, roots) in loaded {
        let checked = check::load_roots(&roots, &[])?;
        warn(&checked);
        methods.push(RevealMethod::Rules { name, program: Box::new(checked.program) });
    }
    Ok(methods)
}

/// Every log mapped whole and thinned, a progress bar over each one's scans.
pub fn map_logs(
    logs: &[PathBuf],
    thinning: &Thinning,
    grid: &gridlore::mapping::LogGrid,
    model: &gridlore::mapping::SensorModel,
    fusion: &gridlore::mapping::FusionOptions,
    bag: &crate::cli::map_log::BagArgs,
) -> miette::Result<Vec<LogCase>> {
    let mut cases = Vec::new();
    for log in logs {
        let scans = crate::cli::map_log::read_scans(log, bag)?;
        if scans.is_empty() {
            return Err(miette!("`{}` holds no FLASER scan", log.display()));
        }
        let bar = scan_progress(2 * scans.len(), &format!("mapping {}", log_name(log)));
        let case = map_case(log, &scans, thinning, grid, model, fusion, &|n| bar.set_position(n as u64))?;
        bar.finish_and_clear();
        cases.push(case);
    }
    Ok(cases)
}

pub fn run(args: Args) -> miette::Result<()> {
    let logs = logs_or_default(args.logs)?;
    let (model, fusion) = args.sensor.model()?;
    let inputs: Vec<&Path> = logs.iter().map(PathBuf::as_path).chain(args.rules.iter().map(PathBuf::as_path)).collect();
    if let Some(dir) = &args.out {
        if let Some(file) =
            ["report.md", "reveal.json"].map(|f| dir.join(f)).into_iter().find(|f| is_same_file(f, &inputs))
        {
            return Err(miette!(
                "refusing to overwrite the input `{}`; choose another folder with `-o`",
                file.display()
            ));
        }
    }
    let methods = programs(&args.rules)?;
    let thinning = args.thin.thinning();
    let grid = args.grid.log_grid(&args.memory);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(gridlore::solve::threads_or_cores(args.threads))
        .build()
        .into_diagnostic()?;
    let started = std::time::Instant::now();
    let cases = pool.install(|| map_logs(&logs, &thinning, &grid, &model, &fusion, &args.bag))?;
    let mapped = started.elapsed().as_secs_f64();
    let bar = crate::cli::progress::bar(
        (cases.len() * methods.len()) as u64,
        "{bar:30} {pos}/{len} derivations, last {msg} {elapsed}",
    );
    let runs = pool.install(|| {
        reveal::run_all(&cases, &methods, &gridlore::derive::DeriveOptions::default(), &|log, method| {
            bar.set_message(format!("{method} on {log}"));
            bar.inc(1);
        })
    })?;
    bar.finish_and_clear();
    let text = reveal::table::markdown(&thinning, &cases, &runs);
    if args.json {
        let summary = reveal::artifacts::summary(&thinning, &cases, &runs);
        out!("{}\n", serde_json::to_string(&summary).into_diagnostic()?)?;
    } else {
        out!("{text}")?;
    }
    if let Some(dir) = &args.out {
        let written = reveal::artifacts::write_all(dir, &thinning, &cases, &runs, &text, args.scale)?;
        errln!("wrote {} files to `{}`", written.len(), dir.display());
    }
    errln!("mapped in {:.1} s, derived in {:.1} s", mapped, started.elapsed().as_secs_f64() - mapped);
    Ok(())
}
