//! `gridlore bench fit`: leave-one-out over the simulated floor plans, then the
//! Intel map with values fitted on the simulations of the other buildings
//! ([`gridlore::bench::fit`]).

use crate::cli::fit::{fit_roots, FitArgs};
use crate::cli::outputs::{errln, out};
use crate::cli::program::RulesArgs;
use crate::cli::sensor_args::scan_progress;
use gridlore::bench::artifacts::{create_dir, json, write};
use gridlore::bench::data;
use gridlore::bench::fit::{fold, percent, report, Fold};
use gridlore::bench::real::{intel::intel_map, office::office_map, RealMap};
use gridlore::fit::{write as fitted, Example, Progress};
use gridlore::map::evidence::Evidence;
use gridlore::mapping::read_log;
use miette::{miette, IntoDiagnostic};
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    rules: RulesArgs,
    /// The floor plans to simulate, 5 cm per pixel (default: every `.png` in `data/plans/`).
    #[arg(long = "plan", value_name = "PNG")]
    plans: Vec<PathBuf>,
    /// Seed of the simulated sensor and pose noise.
    #[arg(long, default_value_t = 1)]
    sim_seed: u64,
    /// The Intel log (default: `data/logs/intel.gfs.log`).
    #[arg(long)]
    log: Option<PathBuf>,
    /// The Intel lab's floor plan, the Intel map's ground truth (default: `data/plans/lab_intel.png`);
    /// its simulation is left out of the Intel fold's training maps.
    #[arg(long)]
    intel_plan: Option<PathBuf>,
    /// Leave out the Intel fold.
    #[arg(long)]
    no_intel: bool,
    #[command(flatten)]
    fit: FitArgs,
    /// Folder for the table (`fit.md`), the summary (`fit.json`) and each fold's fitted rules.
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    out: Option<PathBuf>,
    /// Leave one laser log out instead, without ground truth (SEMANTICS §9.4): fit `--reveal` on the
    /// other logs, score the left-out one with the shipped and fitted values and both filters.
    /// Default program: rules/scans.rules.
    #[arg(long)]
    reveal: bool,
    /// The logs of `--reveal` (repeatable; default: the three logs of `data/logs`).
    #[arg(long = "reveal-log", value_name = "LOG", requires = "reveal")]
    reveal_logs: Vec<PathBuf>,
    #[command(flatten)]
    thin: super::reveal::ThinArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    if args.reveal {
        return run_reveal(&args);
    }
    let roots = fit_roots(&args.rules)?;
    let options = args.fit.options()?;
    let plans = if args.plans.is_empty() { default_plans()? } else { args.plans.clone() };
    let mut sims = Vec::new();
    for plan in &plans {
        let bar = scan_progress(0, &format!("simulating {}", plan.display()));
        let map = office_map(plan, args.sim_seed, &|done| bar.set_position(done as u64))?;
        bar.finish_and_clear();
        sims.push((plan.clone(), example(&stem(plan), map)));
    }
    let mut folds: Vec<Fold> = Vec::new();
    let overrides = &args.rules.overrides;
    for (i, (_, held_out)) in sims.iter().enumerate() {
        let train: Vec<Example> = sims.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, s)| s.1.clone()).collect();
        folds.push(run_fold(&roots, overrides, &train, held_out, &options, args.out.as_deref())?);
    }
    if !args.no_intel {
        let log = data::resolve(args.log.clone(), "logs/intel.gfs.log", "laser log", "--log")?;
        let plan = data::resolve(args.intel_plan.clone(), "plans/lab_intel.png", "floor plan", "--intel-plan")?;
        let scans = read_log(&log)?;
        let bar = scan_progress(scans.len(), "mapping the Intel log");
        let map = intel_map(&log, &scans, &plan, &|done| bar.set_position(done as u64))?;
        bar.finish_and_clear();
        let held_out = example("intel", map);
        let same = |p: &Path| p.canonicalize().ok() == plan.canonicalize().ok();
        let train: Vec<Example> = sims.iter().filter(|(p, _)| !same(p)).map(|(_, e)| e.clone()).collect();
        folds.push(run_fold(&roots, overrides, &train, &held_out, &options, args.out.as_deref())?);
    }
    let text = format!(
        "# gridlore fit, leave one out (objective {}, plans simulated with seed {})\n\n{}",
        options.objective.label(),
        args.sim_seed,
        report(&folds)
    );
    out!("{text}")?;
    if let Some(dir) = &args.out {
        write(&dir.join("fit.md"), text.as_bytes())?;
        json(&dir.join("fit.json"), &folds)?;
        errln!("wrote {}", dir.display());
    }
    Ok(())
}

/// One fold, its fitted rules written into `out` as `fitted-NAME.rules`.
fn run_fold(
    roots: &[gridlore::check::Root],
    overrides: &[(String, String)],
    train: &[Example],
    held_out: &Example,
    options: &gridlore::fit::FitOptions,
    out: Option<&Path>,
) -> miette::Result<Fold> {
    let bar = crate::cli::progress::bar(0, "{spinner} {prefix}: {msg} · {pos} derivations {elapsed}");
    bar.set_prefix(format!("leaving out {}", held_out.name));
    let progress = |p: Progress| match p {
        Progress::Round { round, level, .. } => bar.set_message(format!("round {round}, step level {level}")),
        Progress::Derived => bar.inc(1),
    };
    let f = fold(roots, overrides, train, held_out, options, &progress)?;
    bar.finish_and_clear();
    errln!(
        "left out {}: ACC {} → {} ({:.0} s)",
        f.held_out,
        percent(f.defaults.metrics().acc),
        percent(f.fitted.metrics().acc),
        f.fit.seconds
    );
    let path = out.map_or_else(|| PathBuf::from("fitted.rules"), |d| d.join(format!("fitted-{}.rules", f.held_out)));
    let root = roots.first().ok_or_else(|| miette!("no rules"))?;
    let values = fitted::values_to_write(roots, overrides, &f.fit)?;
    let text = fitted::fitted_source(root, &path, &values, &fitted::header(&f.fit))?;
    if let Some(dir) = out {
        create_dir(dir)?;
        write(&path, text.as_bytes())?;
    }
    Ok(f)
}

fn example(name: &str, map: RealMap) -> Example {
    let evidence = Some(Arc::new(Evidence::of_masses(&map.masses)));
    Example { name: name.to_string(), input: map.input, evidence, truth: map.truth }
}

fn stem(path: &Path) -> String {
    path.file_stem().map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned())
}

/// Every `.png` in the repository's `data/plans/`, by name.
fn default_plans() -> miette::Result<Vec<PathBuf>> {
    let any = data::resolve(None, "plans/office_a.png", "floor plan", "--plan")?;
    let dir = any.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut plans: Vec<PathBuf> = std::fs::read_dir(&dir)
        .into_diagnostic()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "png"))
        .collect();
    plans.sort();
    Ok(plans)
}

/// `--reveal`: leave one log out, the thinned log in and its full map as truth.
fn run_reveal(args: &Args) -> miette::Result<()> {
    let roots = if args.rules.rules.is_empty() {
        let (name, text) = super::reveal::DEFAULT_PROGRAMS[1];
        vec![gridlore::check::Root::text(format!("{name}.rules"), text)]
    } else {
        fit_roots(&args.rules)?
    };
    let mut options = args.fit.options()?;
    if args.fit.objective.is_none() {
        options.objective = gridlore::fit::Objective::Precise;
    }
    let logs = super::reveal::logs_or_default(args.reveal_logs.clone())?;
    let thinning = args.thin.thinning();
    let grid = gridlore::mapping::LogGrid {
        max_cells: gridlore::ground::limit::default_limit() / gridlore::mapping::BYTES_PER_CELL,
        ..Default::default()
    };
    let (model, fusion) = (gridlore::mapping::SensorModel::default(), gridlore::mapping::FusionOptions::default());
    let cases = super::reveal::map_logs(&logs, &thinning, &grid, &model, &fusion, &Default::default())?;
    let mut folds = Vec::new();
    let mut filters =
        String::from("| Left out | precision floor | larger-mass filter: recall | precision |\n|---|--:|--:|--:|\n");
    for (i, case) in cases.iter().enumerate() {
        let others: Vec<_> = cases.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, c)| c.clone()).collect();
        let train: Vec<Example> = others.iter().map(|c| c.example()).collect();
        let mut fold_options = options.clone();
        if args.fit.precision_floor.is_none() {
            if let Some(p) = gridlore::bench::reveal::case::larger_mass_precision(&others) {
                fold_options.precision_floor = p;
            }
        }
        let held_out = case.example();
        let lm = gridlore::eval::larger_mass::larger_mass(&case.thinned);
        let lm = gridlore::eval::metrics::count(&held_out.input, &lm, &held_out.truth).into_diagnostic()?;
        filters.push_str(&format!(
            "| {} | {:.2} % | {} | {} |\n",
            case.name,
            100.0 * fold_options.precision_floor,
            percent(lm.metrics().cor_d),
            percent(lm.metrics().acc)
        ));
        folds.push(run_fold(&roots, &args.rules.overrides, &train, &held_out, &fold_options, args.out.as_deref())?);
    }
    let text = format!(
        "# gridlore fit --reveal, leave one log out ({}, objective {}; CorD is the recall, ACC the precision on the revealed cells)\n\n{}\n{}",
        thinning.label(),
        options.objective.label(),
        report(&folds),
        filters
    );
    out!("{text}")?;
    if let Some(dir) = &args.out {
        write(&dir.join("fit.md"), text.as_bytes())?;
        json(&dir.join("fit.json"), &folds)?;
        errln!("wrote {}", dir.display());
    }
    Ok(())
}
