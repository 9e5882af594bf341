//! `gridlore bench solve`: how solving scales with the map, per stage, with
//! and without decomposition, and against an external exact MaxSAT solver
//! (for example RC2 of PySAT: `bench/solve.sh` installs it and passes
//! `--external "python3 bench/rc2.py"`) run side by side on the same WCNF.
//!
//! Every configuration runs in a child process of this binary (`bench
//! solve-run`), several times; the table shows medians of the times and of
//! the peak resident memory of the child.

use super::solve_run::Measured;
use crate::cli::outputs::outln;
use gridlore::format::output::ScratchDir;
use miette::{miette, IntoDiagnostic, WrapErr};
use std::process::Command;
use std::time::{Duration, Instant};

#[derive(clap::Args)]
pub struct Args {
    /// Map sizes, `N` for N × N or `WxH`.
    #[arg(long, value_delimiter = ',', default_value = "100,200,400,569x567")]
    sizes: Vec<String>,
    /// Wall window lengths (`wall_len`).
    #[arg(long, value_delimiter = ',', default_value = "6,23")]
    wall_len: Vec<u32>,
    /// Runs per configuration (medians are reported).
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Seconds a monolithic solve (decomposition off) may take before it stops with bounds.
    #[arg(long, default_value_t = 60.0)]
    mono_timeout: f64,
    /// Skip the runs with decomposition off.
    #[arg(long)]
    no_mono: bool,
    /// An external exact MaxSAT solver, run as `CMD FILE.wcnf` on the exported WCNF (old `p wcnf`
    /// format); it must print the optimum as a line `o COST`.
    #[arg(long, value_name = "CMD")]
    external: Option<String>,
    /// Seconds the external solver may take.
    #[arg(long, default_value_t = 600.0)]
    external_timeout: f64,
}

fn parse_size(s: &str) -> miette::Result<(u32, u32)> {
    let bad = || miette!(help = "use N or WxH, e.g. 400 or 569x567", "bad map size `{s}`");
    match s.split_once('x') {
        Some((w, h)) => Ok((w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?)),
        None => {
            let n = s.trim().parse().map_err(|_| bad())?;
            Ok((n, n))
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn child(w: u32, h: u32, wall_len: u32, mono: Option<f64>, wcnf: Option<&std::path::Path>) -> miette::Result<Measured> {
    let exe = std::env::current_exe().into_diagnostic()?;
    let mut cmd = Command::new(exe);
    cmd.args(["bench", "solve-run", "--width", &w.to_string(), "--height", &h.to_string()]);
    cmd.args(["--wall-len", &wall_len.to_string()]);
    if let Some(t) = mono {
        cmd.args(["--no-decompose", "--timeout", &t.to_string()]);
    }
    if let Some(p) = wcnf {
        cmd.arg("--wcnf").arg(p);
    }
    let out = cmd.output().into_diagnostic()?;
    if !out.status.success() {
        return Err(miette!("a benchmark run failed: {}", String::from_utf8_lossy(&out.stderr)));
    }
    serde_json::from_slice(&out.stdout).into_diagnostic().wrap_err("reading a benchmark run's result")
}

/// Runs the external solver on `wcnf`; its optimum (`o COST`) and wall-clock seconds.
fn external(cmd: &str, wcnf: &std::path::Path, timeout: f64) -> miette::Result<(Option<u64>, f64)> {
    let mut parts = cmd.split_whitespace();
    let program = parts.next().ok_or_else(|| miette!("empty --external command"))?;
    let t = Instant::now();
    let mut child = Command::new(program)
        .args(parts)
        .arg(wcnf)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot start `{cmd}`"))?;
    let deadline = Duration::from_secs_f64(timeout);
    loop {
        if child.try_wait().into_diagnostic()?.is_some() {
            break;
        }
        if t.elapsed() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            return Ok((None, t.elapsed().as_secs_f64()));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let secs = t.elapsed().as_secs_f64();
    let out = child.wait_with_output().into_diagnostic()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let cost = text.lines().rev().find_map(|l| l.strip_prefix("o ")).and_then(|c| c.trim().parse().ok());
    Ok((cost, secs))
}

pub fn run(args: Args) -> miette::Result<()> {
    if args.runs == 0 {
        return Err(miette!("--runs must be at least 1"));
    }
    let sizes: Vec<(u32, u32)> = args.sizes.iter().map(|s| parse_size(s)).collect::<Result<_, _>>()?;
    // Removed however the run ends, signals included.
    let scratch = ScratchDir::new_in(&std::env::temp_dir(), "gridlore-bench-solve").into_diagnostic()?;
    let dir = scratch.path();
    outln!("| map | uncertain | wall_len | decomposition | ground s | lower s | solve s | total s | peak MB | components | variables | clauses | optimum | proven | external s | external optimum |")?;
    outln!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    for (w, h) in &sizes {
        for wall_len in &args.wall_len {
            let modes: &[bool] = if args.no_mono { &[true] } else { &[true, false] };
            for &decompose in modes {
                let mono = (!decompose).then_some(args.mono_timeout);
                let wcnf = dir.join(format!("{w}x{h}_{wall_len}.wcnf"));
                let wants_wcnf = decompose && args.external.is_some();
                let runs: Vec<Measured> = (0..args.runs)
                    .map(|i| child(*w, *h, *wall_len, mono, (wants_wcnf && i == 0).then_some(wcnf.as_path())))
                    .collect::<Result<_, _>>()?;
                let m = |f: fn(&Measured) -> f64| median(runs.iter().map(f).collect());
                let first = &runs[0];
                let (ext_s, ext_opt) = match (&args.external, wants_wcnf) {
                    (Some(cmd), true) => {
                        let (cost, secs) = external(cmd, &wcnf, args.external_timeout)?;
                        let _ = std::fs::remove_file(&wcnf);
                        let shown = match cost {
                            Some(c) => {
                                let total = c + first.offset;
                                let agree = if total == first.falsified_weight { "= ours" } else { "≠ ours" };
                                format!("{total} {agree}")
                            }
                            None => format!("timeout after {:.0} s", args.external_timeout),
                        };
                        (format!("{secs:.2}"), shown)
                    }
                    _ => ("–".to_owned(), "–".to_owned()),
                };
                outln!(
                    "| {w}×{h} | {:.0} % | {wall_len} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.0} | {} | {} | {} | {} | {} | {ext_s} | {ext_opt} |",
                    first.uncertain * 100.0,
                    if decompose { "on" } else { "off" },
                    m(|r| r.ground),
                    m(|r| r.lower),
                    m(|r| r.solve),
                    m(|r| r.total),
                    m(|r| r.peak_mb),
                    first.components,
                    first.variables,
                    first.clauses,
                    if first.optimal { first.falsified_weight.to_string() } else { format!("{}..{}", first.lower_bound, first.falsified_weight) },
                    if runs.iter().all(|r| r.optimal) { "yes" } else { "no" },
                )?;
            }
        }
    }
    outln!(
        "\nmedians of {} runs per row, each in its own process (peak MB = its VmHWM); decomposition off stops after {} s",
        args.runs, args.mono_timeout
    )?;
    Ok(())
}
