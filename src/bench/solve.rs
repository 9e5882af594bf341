//! Solver scaling (`gridlore bench solve`): generated office maps of growing
//! size, time and peak memory per stage, with and without decomposition, and
//! an external exact MaxSAT solver (for example RC2 of PySAT: `bench/solve.sh`
//! installs it and passes `--external "python3 bench/rc2.py"`) run side by
//! side on the same WCNF.
//!
//! Every configuration runs in a child process of the `gridlore` binary
//! (`bench solve-run`, [`measure`] on the child's side), several times; the
//! table shows medians of the times and of the child's peak resident memory.

use super::markdown::median;
use super::memory::peak_rss;
use crate::check::LoadFailure;
use crate::derive::{run as run_pipeline, DeriveError, DeriveOptions};
use crate::format::output::write_atomically;
use crate::format::wcnf::{write_wcnf, Names, WcnfFormat};
use crate::generate::synth::{office, Uncertainty};
use crate::solve::{sat::Backend, SolveOptions};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// One configuration: a generated map and how it is solved.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveCase {
    /// Width of the generated office map, in cells.
    pub width: u32,
    /// Its height, in cells.
    pub height: u32,
    /// The office rules' `wall_len`: the wall window, in cells.
    pub wall_len: u32,
    /// Seed of the generated map.
    pub seed: u64,
    /// Solve independent components separately; `false`: one OLL run over the whole CNF (`--no-decompose`).
    pub decompose: bool,
    /// Seconds the whole derivation may take before it stops with bounds.
    pub timeout: Option<Duration>,
    /// The SAT back-end under OLL (`--sat`).
    pub backend: Backend,
}

/// What one run measured, the JSON line a child prints.
#[derive(serde::Serialize, serde::Deserialize, Clone, Debug)]
pub struct Measured {
    /// Seconds grounding the rules over the map.
    pub ground: f64,
    /// Seconds lowering the ground formulas to weighted CNF.
    pub lower: f64,
    /// Seconds solving the weighted CNF.
    pub solve: f64,
    /// Seconds checking the result before it is reported; 0 when the JSON has no such field.
    #[serde(default)]
    pub certify: f64,
    /// Wall-clock seconds of the whole derivation in the child (generating the map and writing the WCNF excluded).
    pub total: f64,
    /// The child's peak resident set size (VmHWM) in MiB.
    pub peak_mb: f64,
    /// True when the falsified weight is proven minimal.
    pub optimal: bool,
    /// Falsified weight of the derived map, the offset included (SEMANTICS §3.4).
    pub falsified_weight: u64,
    /// Proven lower bound on the falsified weight.
    pub lower_bound: u64,
    /// Weight of the soft instances folded to `false` (SEMANTICS §3.5); added to an external solver's cost.
    pub offset: u64,
    /// CNF variables: two per uncertain cell plus the auxiliary ones.
    pub variables: u32,
    /// Hard clauses plus weighted soft literals of the CNF.
    pub clauses: usize,
    /// Independent components solved (1 without decomposition).
    pub components: usize,
    /// Fraction of the generated map's cells that are Θ or ∅ (0.37 = 37 %).
    pub uncertain: f64,
}

/// A scaling run failed.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum SolveBenchError {
    /// `--sizes 10y10`.
    #[error("bad map size `{0}`")]
    #[diagnostic(code(gridlore::bench::size), help("use N or WxH, e.g. 400 or 569x567"))]
    Size(String),
    /// The office rules with the wall window do not check (`--wall-len 0`).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Rules(Box<LoadFailure>),
    /// The derivation failed in the child: e.g. the `--mono-timeout` deadline passed while grounding.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Derive(Box<DeriveError>),
    /// The WCNF for the external solver cannot be written.
    #[error("cannot write `{}`", path.display())]
    #[diagnostic(code(gridlore::bench::write))]
    Wcnf {
        /// The `--wcnf` file the child was to write.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A child process or the external solver cannot be started or waited for.
    #[error("cannot run `{command}`")]
    #[diagnostic(code(gridlore::bench::spawn))]
    Spawn {
        /// The command: `EXE bench solve-run`, or the `--external` command line.
        command: String,
        /// The error of starting it, waiting for it or collecting its output.
        #[source]
        source: std::io::Error,
    },
    /// A child process exited with an error.
    #[error("a benchmark run failed: {stderr}")]
    #[diagnostic(code(gridlore::bench::child))]
    Child {
        /// What the child wrote to standard error (invalid UTF-8 replaced).
        stderr: String,
    },
    /// A child process printed something other than its measurement.
    #[error("reading a benchmark run's result")]
    #[diagnostic(code(gridlore::bench::child_output))]
    ChildOutput(#[source] serde_json::Error),
}

/// `N` for N × N or `WxH`.
///
/// # Errors
/// [`SolveBenchError::Size`].
pub fn parse_size(s: &str) -> Result<(u32, u32), SolveBenchError> {
    let bad = || SolveBenchError::Size(s.to_owned());
    match s.split_once('x') {
        Some((w, h)) => Ok((w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?)),
        None => {
            let n = s.trim().parse().map_err(|_| bad())?;
            Ok((n, n))
        }
    }
}

/// The child's side: generates the map, derives it with the office rules and
/// measures; also writes the WCNF (old format) to `wcnf` when given.
///
/// # Errors
/// The rules do not check for the wall window, the derivation fails, or the WCNF cannot be written.
pub fn measure(case: &SolveCase, wcnf: Option<&Path>) -> Result<Measured, SolveBenchError> {
    let map = office(case.width, case.height, case.seed, Uncertainty::INTEL_LIKE).fused;
    let overrides = vec![("wall_len".to_owned(), case.wall_len.to_string())];
    let program = crate::check::load(crate::OFFICE_RULES_NAME, crate::OFFICE_RULES, &overrides)
        .map_err(|e| SolveBenchError::Rules(Box::new(e)))?
        .program;
    let options = DeriveOptions {
        solve: SolveOptions { threads: 0, timeout: case.timeout, decompose: case.decompose, backend: case.backend },
        ..DeriveOptions::default()
    };
    let t = Instant::now();
    let r = run_pipeline(&program, &map, &options).map_err(|e| SolveBenchError::Derive(Box::new(e)))?;
    let total = t.elapsed().as_secs_f64();
    let peak = peak_rss().map_or(0.0, |b| b as f64 / (1024.0 * 1024.0));
    if let Some(path) = wcnf {
        let (g, cnf) = (&r.grounding, &r.cnf);
        write_atomically(path, |w| write_wcnf(w, &program, g, cnf, WcnfFormat::WcnfOld, Names::None))
            .map_err(|source| SolveBenchError::Wcnf { path: path.to_owned(), source })?;
    }
    let (d, cnf) = (&r.derivation, &r.cnf);
    let f = map.fractions();
    let s = &d.stats;
    Ok(Measured {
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
    })
}

/// The parent's side: one run of `case` in a child process of the `gridlore` binary `exe`.
///
/// # Errors
/// The child cannot be started, fails, or prints no measurement.
pub fn run_child(exe: &Path, case: &SolveCase, wcnf: Option<&Path>) -> Result<Measured, SolveBenchError> {
    let mut cmd = Command::new(exe);
    cmd.args(["bench", "solve-run", "--width", &case.width.to_string(), "--height", &case.height.to_string()]);
    cmd.args(["--wall-len", &case.wall_len.to_string(), "--seed", &case.seed.to_string()]);
    cmd.args(["--sat", case.backend.name()]);
    if !case.decompose {
        cmd.arg("--no-decompose");
    }
    if let Some(t) = case.timeout {
        cmd.args(["--timeout", &t.as_secs_f64().to_string()]);
    }
    if let Some(p) = wcnf {
        cmd.arg("--wcnf").arg(p);
    }
    let spawn = |source| SolveBenchError::Spawn { command: format!("{} bench solve-run", exe.display()), source };
    let out = cmd.stdin(Stdio::null()).output().map_err(spawn)?;
    if !out.status.success() {
        return Err(SolveBenchError::Child { stderr: String::from_utf8_lossy(&out.stderr).into_owned() });
    }
    serde_json::from_slice(&out.stdout).map_err(SolveBenchError::ChildOutput)
}

/// What the external solver did: its optimum (`o COST`, `None` when it timed
/// out or printed none) and its wall-clock seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct External {
    /// The cost on its last `o` line (gridlore's offset not included); `None` after a timeout or without one.
    pub cost: Option<u64>,
    /// Wall-clock seconds from start to exit or kill, reading the file included (polled every 20 ms).
    pub seconds: f64,
    /// True when it was killed at the timeout.
    pub timed_out: bool,
}

/// Runs `cmd FILE.wcnf` (the command split at white space), stopping it after `timeout` seconds.
///
/// # Errors
/// The command is empty or cannot be started.
pub fn external(cmd: &str, wcnf: &Path, timeout: f64) -> Result<External, SolveBenchError> {
    let spawn = |source| SolveBenchError::Spawn { command: cmd.to_owned(), source };
    let mut parts = cmd.split_whitespace();
    let program = parts
        .next()
        .ok_or_else(|| spawn(std::io::Error::new(std::io::ErrorKind::InvalidInput, "empty --external command")))?;
    let t = Instant::now();
    let mut child = Command::new(program)
        .args(parts)
        .arg(wcnf)
        .stdout(Stdio::piped())
        .stdin(Stdio::null())
        .spawn()
        .map_err(spawn)?;
    // Read while it runs: a solver that prints more than a pipe holds (a `v`
    // line of many variables) would otherwise block until the timeout.
    let reader = child.stdout.take().map(|mut out| {
        std::thread::spawn(move || {
            let mut text = Vec::new();
            let _ = std::io::Read::read_to_end(&mut out, &mut text);
            text
        })
    });
    let deadline = Duration::try_from_secs_f64(timeout).unwrap_or(Duration::MAX);
    loop {
        if child.try_wait().map_err(spawn)?.is_some() {
            break;
        }
        if t.elapsed() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            return Ok(External { cost: None, seconds: t.elapsed().as_secs_f64(), timed_out: true });
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let seconds = t.elapsed().as_secs_f64();
    let out = reader.and_then(|r| r.join().ok()).unwrap_or_default();
    let text = String::from_utf8_lossy(&out);
    let cost = text.lines().rev().find_map(|l| l.strip_prefix("o ")).and_then(|c| c.trim().parse().ok());
    Ok(External { cost, seconds, timed_out: false })
}

/// The table's header lines.
pub const HEADER: &str = "| map | uncertain | wall_len | decomposition | ground s | lower s | solve s | total s | peak MB | components | variables | clauses | optimum | proven | external s | external optimum |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|";

/// One table row: medians of `runs` (at least one) of `case`, and the external solver's result.
pub fn row(case: &SolveCase, runs: &[Measured], external: Option<&External>, external_timeout: f64) -> String {
    let Some(first) = runs.first() else { return String::new() };
    let m = |f: fn(&Measured) -> f64| median(runs.iter().map(f).collect());
    let (ext_s, ext_opt) = match external {
        Some(e) => {
            let shown = match e.cost {
                Some(c) => {
                    let total = c + first.offset;
                    let agree = if total == first.falsified_weight { "= ours" } else { "≠ ours" };
                    format!("{total} {agree}")
                }
                None if e.timed_out => format!("timeout after {external_timeout:.0} s"),
                None => "no `o` line".to_owned(),
            };
            (format!("{:.2}", e.seconds), shown)
        }
        None => ("–".to_owned(), "–".to_owned()),
    };
    format!(
        "| {}×{} | {:.0} % | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.0} | {} | {} | {} | {} | {} | {ext_s} | {ext_opt} |",
        case.width,
        case.height,
        first.uncertain * 100.0,
        case.wall_len,
        if case.decompose { "on" } else { "off" },
        m(|r| r.ground),
        m(|r| r.lower),
        m(|r| r.solve),
        m(|r| r.total),
        m(|r| r.peak_mb),
        first.components,
        first.variables,
        first.clauses,
        if first.optimal {
            first.falsified_weight.to_string()
        } else {
            format!("{}..{}", first.lower_bound, first.falsified_weight)
        },
        if runs.iter().all(|r| r.optimal) { "yes" } else { "no" },
    )
}
