//! One measured solve of a generated office map, printed as one JSON line:
//! what `bench solve` runs in a child process per configuration, so that the
//! peak resident memory it reports (VmHWM) belongs to that run alone.

use crate::cli::outputs::outln;
use gridlore::derive::{run as run_pipeline, DeriveOptions};
use gridlore::format::output::write_atomically;
use gridlore::format::wcnf::{write_wcnf, Names, WcnfFormat};
use gridlore::generate::synth::{office, Uncertainty};
use gridlore::solve::SolveOptions;
use miette::IntoDiagnostic;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    #[arg(long)]
    pub width: u32,
    #[arg(long)]
    pub height: u32,
    #[arg(long)]
    pub wall_len: u32,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long)]
    pub no_decompose: bool,
    #[arg(long)]
    pub timeout: Option<f64>,
    /// The SAT back-end.
    #[arg(long, default_value = "cadical", value_parser = crate::cli::solve::parse_backend)]
    pub sat: gridlore::solve::sat::Backend,
    /// Also write the WCNF (old format) here, for an external solver.
    #[arg(long)]
    pub wcnf: Option<PathBuf>,
}

#[derive(serde::Serialize, serde::Deserialize, Clone, Debug)]
pub struct Measured {
    pub ground: f64,
    pub lower: f64,
    pub solve: f64,
    #[serde(default)]
    pub certify: f64,
    pub total: f64,
    pub peak_mb: f64,
    pub optimal: bool,
    pub falsified_weight: u64,
    pub lower_bound: u64,
    pub offset: u64,
    pub variables: u32,
    pub clauses: usize,
    pub components: usize,
    pub uncertain: f64,
}

/// Peak resident set size of this process, in MB (Linux `/proc/self/status`).
pub fn peak_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(0.0, |kb| kb / 1024.0)
}

pub fn run(args: Args) -> miette::Result<()> {
    let map = office(args.width, args.height, args.seed, Uncertainty::INTEL_LIKE).fused;
    let overrides = vec![("wall_len".to_owned(), args.wall_len.to_string())];
    let program = gridlore::check::load("office.rules (built in)", gridlore::OFFICE_RULES, &overrides)?.program;
    let options = DeriveOptions {
        solve: SolveOptions {
            threads: 0,
            timeout: crate::cli::solve::timeout_of("--timeout", args.timeout)?,
            decompose: !args.no_decompose,
            backend: args.sat,
        },
        ..DeriveOptions::default()
    };
    let t = Instant::now();
    let r = run_pipeline(&program, &map, &options)?;
    let total = t.elapsed().as_secs_f64();
    let peak = peak_mb();
    if let Some(path) = &args.wcnf {
        let (g, cnf) = (&r.grounding, &r.cnf);
        write_atomically(path, |w| write_wcnf(w, &program, g, cnf, WcnfFormat::WcnfOld, Names::None))
            .into_diagnostic()?;
    }
    let (d, cnf) = (&r.derivation, &r.cnf);
    let f = map.fractions();
    let s = &d.stats;
    let m = Measured {
        ground: s.seconds.ground,
        lower: s.seconds.lower,
        solve: s.seconds.solve,
        certify: s.seconds.certify,
        total,
        peak_mb: peak,
        optimal: d.optimal,
        falsified_weight: d.falsified_weight,
        lower_bound: d.lower_bound,
        offset: cnf.offset,
        variables: s.variables,
        clauses: s.hard_clauses + s.soft_literals,
        components: s.components,
        uncertain: f.unknown + f.conflict,
    };
    outln!("{}", serde_json::to_string(&m).into_diagnostic()?)?;
    Ok(())
}
