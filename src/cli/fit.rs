//! `gridlore fit`: learn the ranged parameters of a rule program from maps with ground truth.

use super::outputs::{ensure_not_input, outln};
use super::program::{roots, RulesArgs};
use super::solve::{timeout_of, SolverArgs};
use gridlore::fit::{self, write, CordGuard, Example, FitOptions, Objective, Progress};
use gridlore::format::output::write_atomically;
use miette::{miette, IntoDiagnostic};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    rules: RulesArgs,
    /// A training map and its ground truth, `MAP:TRUTH` (MAP any map format, a mass map's masses
    /// kept for the rules; TRUTH a categorical map); repeatable, the maps' cells are pooled.
    #[arg(long, value_name = "MAP:TRUTH", required_unless_present = "reveal")]
    train: Vec<String>,
    /// A map scored before and after but never used to choose values, `MAP:TRUTH`; repeatable.
    #[arg(long, value_name = "MAP:TRUTH")]
    validate: Vec<String>,
    /// A laser log to fit on without ground truth (repeatable): the log thinned (`--keep`, `--first`,
    /// `--beams`) is the input, the map of the whole log the truth on the cells the thinned map left
    /// uncertain (SEMANTICS §9.4). The objective is then `precise` unless `--objective` says otherwise.
    #[arg(long, value_name = "LOG")]
    reveal: Vec<PathBuf>,
    /// A laser log scored like `--reveal` before and after, never used to choose values; repeatable.
    #[arg(long, value_name = "LOG")]
    validate_reveal: Vec<PathBuf>,
    #[command(flatten)]
    thin: super::bench::reveal::ThinArgs,
    #[command(flatten)]
    search: FitArgs,
    /// Write the fitted rules here: the rules file with the fitted values and a comment block (`-`: standard output).
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
}

/// The root of the program to fit: the one `--rules` file, or the built-in
/// office rules with their fitting ranges (`rules/office-fit.rules`).
pub fn fit_roots(rules: &RulesArgs) -> miette::Result<Vec<gridlore::check::Root>> {
    match rules.rules.len() {
        0 => Ok(vec![gridlore::check::Root::text(gridlore::OFFICE_FIT_RULES_NAME, gridlore::OFFICE_FIT_RULES)]),
        1 => roots(&rules.rules),
        n => Err(miette!(
            help = "put the other files in `include \"FILE\"` lines of one file and fit that one",
            "`fit` writes one rules file: give one `--rules` file, not {n}"
        )),
    }
}

/// How the search runs: shared by `fit` and `bench fit`.
#[derive(clap::Args)]
pub struct FitArgs {
    /// The figure to maximise on the training maps (default `acc`; `precise` with `--reveal`).
    #[arg(long, value_enum)]
    pub objective: Option<Objective>,
    /// The precision at which `--objective precise` breaks even: a wrong cell costs p / (1 − p) right
    /// ones (default: with `--reveal`, the larger-mass filter's precision on the training logs; else 0.5).
    #[arg(long, value_name = "P")]
    pub precision_floor: Option<f64>,
    /// Refuse values that lower the training CorD more than this many points below the start's.
    #[arg(long, value_name = "POINTS", default_value_t = 1.0)]
    max_cord_loss: f64,
    /// Apply --max-cord-loss to each training map, or to their pooled cells.
    #[arg(long, value_enum, default_value_t = CordGuard::EachMap)]
    cord_guard: CordGuard,
    /// Stop searching after this many seconds and keep the best values found.
    #[arg(long, value_name = "S")]
    budget: Option<f64>,
    /// Stop after this many rounds (a round scores every one-parameter step from the current values).
    #[arg(long, value_name = "N")]
    rounds: Option<usize>,
    /// After the search from the defaults, search again from this many seeded random starts.
    #[arg(long, value_name = "N", default_value_t = 0)]
    restarts: usize,
    /// Seed of the random starts.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Fit only these parameters (comma-separated or repeated); default: every parameter with a range.
    #[arg(long, value_name = "NAME", value_delimiter = ',')]
    only: Vec<String>,
    #[command(flatten)]
    solver: SolverArgs,
}

impl FitArgs {
    pub fn options(&self) -> miette::Result<FitOptions> {
        let budget = timeout_of("--budget", self.budget)?;
        if self.max_cord_loss.is_nan() || self.max_cord_loss < 0.0 {
            return Err(miette!(
                help = "give a number of points ≥ 0",
                "invalid --max-cord-loss `{}`",
                self.max_cord_loss
            ));
        }
        let mut derive = self.solver.options()?;
        let threads = derive.solve.threads;
        derive.solve.threads = 1;
        if let Some(p) = self.precision_floor {
            if !(0.0..1.0).contains(&p) {
                return Err(miette!(help = "give a precision in [0, 1), e.g. 0.98", "invalid --precision-floor `{p}`"));
            }
        }
        Ok(FitOptions {
            objective: self.objective.unwrap_or_default(),
            precision_floor: self.precision_floor.unwrap_or(fit::objective::DEFAULT_PRECISION_FLOOR),
            max_cord_loss: self.max_cord_loss,
            cord_guard: self.cord_guard,
            budget,
            max_rounds: self.rounds,
            restarts: self.restarts,
            seed: self.seed,
            only: self.only.clone(),
            threads,
            derive,
        })
    }
}

pub fn run(args: Args) -> miette::Result<()> {
    let roots = fit_roots(&args.rules)?;
    let paths: Vec<&Path> = args.rules.paths().collect();
    let split = |pairs: &[String]| pairs.iter().map(|s| split_pair(s)).collect::<miette::Result<Vec<_>>>();
    let (train_pairs, validate_pairs) = (split(&args.train)?, split(&args.validate)?);
    let mut inputs: Vec<&Path> = paths.clone();
    for (m, t) in train_pairs.iter().chain(&validate_pairs) {
        inputs.push(m);
        inputs.push(t);
    }
    inputs.extend(args.reveal.iter().chain(&args.validate_reveal).map(PathBuf::as_path));
    ensure_not_input(&args.output, &inputs)?;
    let (mut train, mut validate) = (examples(&train_pairs)?, examples(&validate_pairs)?);
    let mut options = args.search.options()?;
    if !args.reveal.is_empty() || !args.validate_reveal.is_empty() {
        let (train_logs, floor) = reveal_examples(&args.reveal, &args.thin)?;
        let (validate_logs, _) = reveal_examples(&args.validate_reveal, &args.thin)?;
        train.extend(train_logs);
        validate.extend(validate_logs);
        if !args.reveal.is_empty() && args.search.objective.is_none() {
            options.objective = Objective::Precise;
        }
        if args.search.precision_floor.is_none() {
            if let Some(p) = floor {
                options.precision_floor = p;
            }
        }
    }
    let bar = super::progress::bar(0, "{spinner} fit {msg} · {pos} derivations {elapsed}");
    let done = AtomicU64::new(0);
    let label = options.objective.label();
    let progress = |p: Progress| match p {
        Progress::Round { round, level, derivations, best } => {
            bar.set_message(format!(
                "round {round}, step level {level}, {derivations} derivations queued, best {label} {}",
                best.map_or_else(|| "–".into(), |b| format!("{:.2} %", b * 100.0))
            ));
        }
        Progress::Derived => {
            done.fetch_add(1, Ordering::Relaxed);
            bar.inc(1);
        }
    };
    let result = fit::fit(&roots, &args.rules.overrides, &train, &validate, &options, &progress);
    bar.finish_and_clear();
    let result = result?;
    let root = roots.first().ok_or_else(|| miette!("no rules"))?;
    let values = write::values_to_write(&roots, &args.rules.overrides, &result)?;
    let text = write::fitted_source(root, &args.output, &values, &write::header(&result))?;
    write_atomically(&args.output, |w| w.write_all(text.as_bytes()))
        .map_err(|e| miette!("cannot write `{}`: {e}", args.output.display()))?;
    // With the rules on standard output, `outln!` sends the report to standard error (ensure_not_input).
    if args.json {
        outln!("{}", serde_json::to_string(&result).into_diagnostic()?)?;
        return Ok(());
    }
    let (before, after) = result.train_pooled();
    let mut lines = vec![format!(
        "fit: {} rounds, {} settings scored, {} derivations, {:.1} s, {}",
        result.rounds,
        result.candidates,
        done.load(Ordering::Relaxed),
        result.seconds,
        result.stop.name()
    )];
    lines.push(format!("train: {}", write::change(options.objective, &before, &after)));
    if !result.validate.is_empty() {
        let (b, a) = result.validate_pooled();
        lines.push(format!("validate: {}", write::change(options.objective, &b, &a)));
    }
    for k in &result.knobs {
        lines.push(format!("{}: {} → {}", k.name, k.start, k.fitted));
    }
    if result.stop == gridlore::fit::Stop::Unsearched {
        lines.push(format!(
            "warning: the ranges were not searched: all {} settings tried besides the start failed{}; narrow the ranges \
             (`param NAME: TYPE = VALUE in LOW..HIGH`)",
            result.failed,
            result.first_failure.as_deref().map(|f| format!(", the first with: {f}")).unwrap_or_default()
        ));
    }
    if args.output.as_os_str() != "-" {
        lines.push(format!("wrote {}", args.output.display()));
    }
    for line in lines {
        outln!("{line}")?;
    }
    Ok(())
}

/// `MAP:TRUTH` as two paths: split at the colon where both sides are files
/// (paths may hold colons), else at the last one.
fn split_pair(text: &str) -> miette::Result<(PathBuf, PathBuf)> {
    let splits: Vec<usize> = text.match_indices(':').map(|(i, _)| i).collect();
    let pair = |i: usize| (PathBuf::from(&text[..i]), PathBuf::from(&text[i + 1..]));
    if let Some(&i) = splits.iter().find(|&&i| {
        let (m, t) = pair(i);
        m.is_file() && t.is_file()
    }) {
        return Ok(pair(i));
    }
    match splits.last() {
        Some(&i) if i > 0 && i + 1 < text.len() => Ok(pair(i)),
        _ => Err(miette!(
            help =
                "write the map and its ground truth with a colon between them: `--train office.npy:office_truth.map`",
            "`{text}` is not `MAP:TRUTH`"
        )),
    }
}

/// The logs of `--reveal` as examples (thinned map in, full map as truth) and the
/// larger-mass filter's pooled precision on them.
fn reveal_examples(
    logs: &[PathBuf],
    thin: &super::bench::reveal::ThinArgs,
) -> miette::Result<(Vec<Example>, Option<f64>)> {
    if logs.is_empty() {
        return Ok((Vec::new(), None));
    }
    let (model, fusion) = (gridlore::mapping::SensorModel::default(), gridlore::mapping::FusionOptions::default());
    let grid = gridlore::mapping::LogGrid {
        max_cells: gridlore::ground::limit::default_limit() / gridlore::mapping::BYTES_PER_CELL,
        ..Default::default()
    };
    let cases = super::bench::reveal::map_logs(logs, &thin.thinning(), &grid, &model, &fusion, &Default::default())?;
    let floor = gridlore::bench::reveal::case::larger_mass_precision(&cases);
    Ok((cases.iter().map(|c| c.example()).collect(), floor))
}

/// The maps of `MAP:TRUTH` pairs, a mass map categorized with its masses kept.
fn examples(pairs: &[(PathBuf, PathBuf)]) -> miette::Result<Vec<Example>> {
    pairs
        .iter()
        .map(|(map, truth)| {
            let (input, evidence) = super::mapfile::read_fused(map)?;
            let evidence = evidence.map(Arc::new);
            let truth = super::mapfile::read(truth)?;
            Ok(Example { name: map.display().to_string(), input, evidence, truth })
        })
        .collect()
}
