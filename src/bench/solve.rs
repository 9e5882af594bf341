//! Solver scaling (`gridlore bench solve`): generated office maps of growing
//! size, time, CPU and peak memory per stage, with and without decomposition,
//! and external exact MaxSAT solvers ("peers": `--external NAME=CMD`, for
//! example RC2 of PySAT, which `bench/solve.sh` installs and passes as
//! `--external rc2="python3 bench/rc2.py"`; `bench/peers.sh` runs eighteen)
//! side by side on the same WCNF, each optimum checked against gridlore's.
//!
//! Every configuration runs in a child process of the `gridlore` binary
//! (`bench solve-run`, [`measure`] on the child's side), several times; the
//! table shows medians of the times and of the child's peak resident memory.

use super::markdown::median;
use super::memory::peak_rss;
use super::process::{self, own_cpu_seconds};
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
    /// Worker threads of the solve (`--threads`; 0: one per core).
    pub threads: usize,
    /// Derive tile by tile, tiles of this side (`--tile`); 0: the whole map at once.
    pub tile: u32,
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
    /// User + system CPU seconds of the same derivation, all threads; 0 when the JSON has no such field.
    #[serde(default)]
    pub cpu: f64,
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
    /// The map cannot be tiled (`--tile 0` in a child, or rules over regions).
    #[error("{0}")]
    #[diagnostic(code(gridlore::bench::tiles))]
    Tiles(String),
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
    /// A bad `--external` argument: `=CMD`, a name and no command, or a name given twice.
    #[error("bad --external `{arg}`: {why}")]
    #[diagnostic(
        code(gridlore::bench::peer),
        help("use --external NAME=CMD, e.g. --external rc2=\"python3 bench/peers/rc2.py\"")
    )]
    Peer {
        /// The argument.
        arg: String,
        /// What is wrong with it.
        why: String,
    },
    /// External solvers proved other optima than gridlore on the same WCNF: a bug in one of them.
    #[error("external optima differ from gridlore's ({} of them): {}", .0.len(), .0.join("; "))]
    #[diagnostic(
        code(gridlore::bench::differs),
        help("both claim to solve the same WCNF exactly, so one of them is wrong; `gridlore bench solve-run --width W --height H --wall-len L --wcnf FILE.wcnf` writes that map's WCNF to rerun the peer on")
    )]
    Differs(Vec<String>),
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
        solve: SolveOptions {
            threads: case.threads,
            timeout: case.timeout,
            decompose: case.decompose,
            backend: case.backend,
        },
        ..DeriveOptions::default()
    };
    if case.tile > 0 {
        return measure_tiled(case, &program, &map, &options);
    }
    let (t, cpu) = (Instant::now(), own_cpu_seconds());
    let r = run_pipeline(&program, &map, &options).map_err(|e| SolveBenchError::Derive(Box::new(e)))?;
    let (total, cpu) = (t.elapsed().as_secs_f64(), own_cpu_seconds() - cpu);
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
        cpu,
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

/// [`measure`] tile by tile (no WCNF: there is no whole CNF); the stages are not
/// apart, so their seconds are 0 and the total is the derivation's.
fn measure_tiled(
    case: &SolveCase,
    program: &crate::ir::Program,
    map: &crate::map::CategoricalMap,
    options: &DeriveOptions,
) -> Result<Measured, SolveBenchError> {
    use crate::tile::{derive_tiled, Plan, TileError};
    let (t, cpu) = (Instant::now(), own_cpu_seconds());
    let failed = |e: TileError| match e {
        TileError::Derive(e) => SolveBenchError::Derive(Box::new(e)),
        other => SolveBenchError::Tiles(other.to_string()),
    };
    let plan = Plan::new(program, map.width(), map.height(), case.tile).map_err(|e| failed(e.into()))?;
    let (d, _) = derive_tiled(program, map, options, &plan, &|_| {}).map_err(failed)?;
    let (total, cpu) = (t.elapsed().as_secs_f64(), own_cpu_seconds() - cpu);
    let peak = peak_rss().map_or(0.0, |b| b as f64 / (1024.0 * 1024.0));
    let f = map.fractions();
    let s = &d.stats;
    Ok(Measured {
        ground: 0.0,
        lower: 0.0,
        solve: 0.0,
        certify: 0.0,
        total,
        cpu,
        peak_mb: peak,
        optimal: d.optimal,
        falsified_weight: d.falsified_weight,
        lower_bound: d.lower_bound,
        // There is no whole CNF; peers are compared with the whole map's row.
        offset: 0,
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
    cmd.args(["--sat", case.backend.name(), "--threads", &case.threads.to_string()]);
    if case.tile > 0 {
        cmd.args(["--tile", &case.tile.to_string()]);
    }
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

/// An external exact MaxSAT solver: `--external NAME=CMD`, or `--external CMD`
/// named after the file name of its first word.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Peer {
    /// Its name in the table.
    pub name: String,
    /// The command line, run as `CMD FILE.wcnf` (split at white space).
    pub command: String,
}

impl Peer {
    /// `NAME=CMD` when the text before the first `=` is a name (letters, digits, `_ . + -`), else `CMD`.
    ///
    /// # Errors
    /// [`SolveBenchError::Peer`]: no command, or an empty name.
    pub fn parse(s: &str) -> Result<Peer, SolveBenchError> {
        let bad = |why: &str| SolveBenchError::Peer { arg: s.to_owned(), why: why.to_owned() };
        let is_name = |n: &str| n.chars().all(|c| c.is_ascii_alphanumeric() || "_.+-".contains(c));
        let (name, command) = match s.split_once('=') {
            Some((n, c)) if is_name(n) => {
                if n.is_empty() {
                    return Err(bad("the name before `=` is empty"));
                }
                (n.to_owned(), c.trim().to_owned())
            }
            _ => {
                let first = s.split_whitespace().next().unwrap_or_default();
                let name = Path::new(first).file_name().map_or(first.into(), |f| f.to_string_lossy());
                (name.into_owned(), s.trim().to_owned())
            }
        };
        if command.is_empty() {
            return Err(bad("there is no command"));
        }
        Ok(Peer { name, command })
    }
}

/// Peers with the same name: the table could not tell them apart.
///
/// # Errors
/// [`SolveBenchError::Peer`] naming the second one.
pub fn check_names(peers: &[Peer]) -> Result<(), SolveBenchError> {
    for (i, p) in peers.iter().enumerate() {
        if peers[..i].iter().any(|q| q.name == p.name) {
            return Err(SolveBenchError::Peer {
                arg: format!("{}={}", p.name, p.command),
                why: format!("a peer is already named `{}`; name them apart with NAME=CMD", p.name),
            });
        }
    }
    Ok(())
}

/// What one run of an external solver did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct External {
    /// The cost on its last `o` line (gridlore's offset not included); `None` after a timeout or without one.
    pub cost: Option<u64>,
    /// Wall-clock seconds from start to exit or kill, starting the interpreter and reading the file included.
    pub seconds: f64,
    /// User + system CPU seconds of it and the children it waited for; `None` where `/proc` is missing.
    pub cpu: Option<f64>,
    /// Its peak resident set (`VmHWM`) in MiB, sampled while it ran; `None` when none was read.
    pub peak_mb: Option<f64>,
    /// True when it was killed at the timeout.
    pub timed_out: bool,
    /// True when it printed `s OPTIMUM FOUND`.
    pub optimum_found: bool,
    /// Its exit code; `None` when killed (at the timeout or by a signal).
    pub exit_code: Option<i32>,
}

impl External {
    /// It ended by itself but not well: by a signal, or a non-zero exit without
    /// `s OPTIMUM FOUND` (MaxSAT Evaluation solvers exit 30 after it).
    pub fn failed(&self) -> bool {
        !self.timed_out && self.exit_code != Some(0) && !(self.optimum_found && self.exit_code.is_some())
    }
}

/// Runs `cmd FILE.wcnf` (the command split at white space), stopping it after
/// `timeout` seconds. Its standard error goes to ours.
///
/// # Errors
/// The command is empty or cannot be started.
pub fn external(cmd: &str, wcnf: &Path, timeout: f64) -> Result<External, SolveBenchError> {
    let spawn = |source| SolveBenchError::Spawn { command: cmd.to_owned(), source };
    let mut parts = cmd.split_whitespace();
    let program = parts
        .next()
        .ok_or_else(|| spawn(std::io::Error::new(std::io::ErrorKind::InvalidInput, "empty --external command")))?;
    let mut command = Command::new(program);
    command.args(parts).arg(wcnf);
    let deadline = Duration::try_from_secs_f64(timeout).unwrap_or(Duration::MAX);
    let done = process::run(&mut command, Some(deadline), false).map_err(spawn)?;
    let text = String::from_utf8_lossy(&done.stdout);
    let timed_out = done.timed_out();
    let cost = if timed_out {
        None
    } else {
        text.lines().rev().find_map(|l| l.strip_prefix("o ")).and_then(|c| c.trim().parse().ok())
    };
    Ok(External {
        cost,
        seconds: done.seconds,
        cpu: done.cpu,
        peak_mb: done.peak_mb,
        timed_out,
        optimum_found: !timed_out && text.lines().any(|l| l.trim_end() == "s OPTIMUM FOUND"),
        exit_code: done.status.and_then(|s| s.code()),
    })
}

/// Runs a peer on one map up to `runs` times: again only while its runs so
/// far took less than `timeout` seconds in all, and never after a timeout or a failure.
///
/// # Errors
/// As [`external`].
pub fn external_runs(cmd: &str, wcnf: &Path, timeout: f64, runs: usize) -> Result<Vec<External>, SolveBenchError> {
    let mut done: Vec<External> = Vec::new();
    while done.len() < runs.max(1) {
        let e = external(cmd, wcnf, timeout)?;
        done.push(e);
        if e.timed_out || e.failed() || done.iter().map(|e| e.seconds).sum::<f64>() >= timeout {
            break;
        }
    }
    Ok(done)
}

/// How a peer's row ends: what its optimum says against ours.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Every run printed our optimum (offset added).
    Agrees,
    /// A run printed another: an exactness disagreement, a bug in one of the two.
    Differs {
        /// Its optimum, gridlore's offset added.
        theirs: u64,
        /// Gridlore's proven optimum.
        ours: u64,
    },
    /// Its cost is within our bounds, which are not proven (no verdict).
    OursUnproven,
    /// Killed at the timeout.
    TimedOut,
    /// Not run: it timed out on a map of no more cells with the same `wall_len`.
    Skipped {
        /// Width of that map.
        width: u32,
        /// Its height.
        height: u32,
    },
    /// It exited non-zero, or by a signal.
    Failed {
        /// Its exit code; `None` for a signal.
        code: Option<i32>,
    },
    /// It exited 0 without an `o COST` line.
    NoCost,
    /// It exited 0 with a cost but without `s OPTIMUM FOUND`: an upper bound, no verdict
    /// (one below our proven optimum is [`Verdict::Differs`]).
    NotProven {
        /// Its best cost, gridlore's offset added.
        theirs: u64,
    },
}

/// The table's header lines. A row per gridlore run (`solver` gridlore,
/// decomposition on or off, a thread count) and one per external solver ("peer"); the last
/// two columns are its wall and CPU seconds over gridlore's with decomposition on and the
/// first thread count asked for.
pub const HEADER: &str = "| map | uncertain | wall_len | solver | decomposition | threads | runs | ground s | lower s | solve s | total s | cpu s | peak MB | components | variables | clauses | optimum | proven | × time | × cpu |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|";

/// `x / base` as `12.3×`; `–` without a base.
fn ratio(x: f64, base: f64) -> String {
    if base > 0.0 && x.is_finite() {
        format!("{:.1}×", x / base)
    } else {
        "–".to_owned()
    }
}

/// Medians of gridlore's runs: wall (total) and CPU seconds, the base of the ratios.
pub fn base_of(runs: &[Measured]) -> (f64, f64) {
    (median(runs.iter().map(|r| r.total).collect()), median(runs.iter().map(|r| r.cpu).collect()))
}

/// A gridlore row: medians of `runs` (at least one) of `case`, with wall and
/// CPU seconds over `base` (gridlore with decomposition on; this row's own medians give `1.0×`).
pub fn row(case: &SolveCase, runs: &[Measured], base: (f64, f64)) -> String {
    let Some(first) = runs.first() else { return String::new() };
    let m = |f: fn(&Measured) -> f64| median(runs.iter().map(f).collect());
    let cpu = m(|r| r.cpu);
    format!(
        "| {}×{} | {:.0} % | {} | gridlore | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.0} | {} | {} | {} | {} | {} | {} | {} |",
        case.width,
        case.height,
        first.uncertain * 100.0,
        case.wall_len,
        match (case.decompose, case.tile) {
            (false, _) => "off".to_owned(),
            (true, 0) => "on".to_owned(),
            (true, t) => format!("tiles {t}"),
        },
        if case.threads == 0 { "all".to_owned() } else { case.threads.to_string() },
        runs.len(),
        m(|r| r.ground),
        m(|r| r.lower),
        m(|r| r.solve),
        m(|r| r.total),
        cpu,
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
        ratio(m(|r| r.total), base.0),
        ratio(cpu, base.1),
    )
}

/// What a peer's runs say against gridlore's result `ours` (the first of its runs with decomposition on).
pub fn verdict(ours: &Measured, runs: &[External], skipped: Option<(u32, u32)>) -> Verdict {
    if let Some((width, height)) = skipped {
        return Verdict::Skipped { width, height };
    }
    for e in runs {
        if e.timed_out {
            return Verdict::TimedOut;
        }
        if e.failed() {
            return Verdict::Failed { code: e.exit_code };
        }
        let Some(cost) = e.cost else { return Verdict::NoCost };
        let theirs = cost + ours.offset;
        if !e.optimum_found {
            // A cost it found is a solution's: below a proven optimum it refutes ours.
            if ours.optimal && theirs < ours.falsified_weight {
                return Verdict::Differs { theirs, ours: ours.falsified_weight };
            }
            return Verdict::NotProven { theirs };
        }
        if !ours.optimal {
            if !(ours.lower_bound..=ours.falsified_weight).contains(&theirs) {
                return Verdict::Differs { theirs, ours: ours.falsified_weight };
            }
            return Verdict::OursUnproven;
        }
        if theirs != ours.falsified_weight {
            return Verdict::Differs { theirs, ours: ours.falsified_weight };
        }
    }
    if runs.is_empty() {
        Verdict::NoCost
    } else {
        Verdict::Agrees
    }
}

/// A peer's row: medians of its runs (a timed-out run counts at the time it was killed),
/// its optimum against `ours`, and its wall and CPU seconds over `base`.
pub fn peer_row(
    case: &SolveCase,
    ours: &Measured,
    base: (f64, f64),
    name: &str,
    runs: &[External],
    verdict: &Verdict,
    timeout: f64,
) -> String {
    let map = format!(
        "| {}×{} | {:.0} % | {} | {name} | – | – |",
        case.width,
        case.height,
        ours.uncertain * 100.0,
        case.wall_len
    );
    let optimum = match verdict {
        Verdict::Agrees | Verdict::OursUnproven => {
            let cost = runs.last().and_then(|e| e.cost).map_or(0, |c| c + ours.offset);
            if *verdict == Verdict::Agrees {
                format!("{cost} = ours")
            } else {
                format!("{cost} (ours unproven)")
            }
        }
        Verdict::Differs { theirs, ours } => format!("**differs: {theirs}** (ours {ours})"),
        Verdict::TimedOut => format!("timeout after {timeout} s"),
        Verdict::Skipped { width, height } => format!("skipped: timed out on {width}×{height}"),
        Verdict::Failed { code: Some(c) } => format!("failed: exit {c}"),
        Verdict::Failed { code: None } => "failed: killed by a signal".to_owned(),
        Verdict::NoCost => "no `o` line".to_owned(),
        Verdict::NotProven { theirs } => format!("{theirs}, not proven"),
    };
    if runs.is_empty() {
        return format!("{map} 0 | – | – | – | – | – | – | – | – | – | {optimum} | – | – | – |");
    }
    let wall = median(runs.iter().map(|e| e.seconds).collect());
    let cpu: Option<Vec<f64>> = runs.iter().map(|e| e.cpu).collect();
    let cpu = cpu.map(median);
    let peak: Vec<f64> = runs.iter().filter_map(|e| e.peak_mb).collect();
    let proven = if runs.iter().all(|e| e.optimum_found) { "yes" } else { "no" };
    let at_least = if *verdict == Verdict::TimedOut { "> " } else { "" };
    format!(
        "{map} {} | – | – | – | {wall:.3} | {} | {} | – | – | – | {optimum} | {proven} | {at_least}{} | {} |",
        runs.len(),
        cpu.map_or("–".to_owned(), |c| format!("{c:.3}")),
        if peak.is_empty() { "–".to_owned() } else { format!("{:.0}", median(peak)) },
        ratio(wall, base.0),
        match cpu {
            Some(c) if *verdict == Verdict::TimedOut => format!("> {}", ratio(c, base.1)),
            Some(c) => ratio(c, base.1),
            None => "–".to_owned(),
        },
    )
}
