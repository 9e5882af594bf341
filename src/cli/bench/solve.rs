//! `gridlore bench solve`: solver scaling ([`gridlore::bench::solve`]).

use crate::cli::outputs::outln;
use gridlore::bench::solve::{self, SolveCase, HEADER};
use gridlore::format::output::ScratchDir;
use miette::{miette, IntoDiagnostic};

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

pub fn run(args: Args) -> miette::Result<()> {
    if args.runs == 0 {
        return Err(miette!("--runs must be at least 1"));
    }
    let mono_timeout = crate::cli::solve::timeout_of("--mono-timeout", Some(args.mono_timeout))?;
    let sizes: Vec<(u32, u32)> = args.sizes.iter().map(|s| solve::parse_size(s)).collect::<Result<_, _>>()?;
    let exe = std::env::current_exe().into_diagnostic()?;
    // Removed however the run ends, signals included.
    let scratch = ScratchDir::new_in(&std::env::temp_dir(), "gridlore-bench-solve").into_diagnostic()?;
    outln!("{HEADER}")?;
    for &(width, height) in &sizes {
        for &wall_len in &args.wall_len {
            let modes: &[bool] = if args.no_mono { &[true] } else { &[true, false] };
            for &decompose in modes {
                let case = SolveCase {
                    width,
                    height,
                    wall_len,
                    seed: 1,
                    decompose,
                    timeout: if decompose { None } else { mono_timeout },
                    backend: gridlore::solve::sat::Backend::default(),
                };
                let wcnf = scratch.path().join(format!("{width}x{height}_{wall_len}.wcnf"));
                let external = args.external.as_deref().filter(|_| decompose);
                let runs: Vec<solve::Measured> = (0..args.runs)
                    .map(|i| solve::run_child(&exe, &case, (external.is_some() && i == 0).then_some(wcnf.as_path())))
                    .collect::<Result<_, _>>()?;
                let ext = match external {
                    Some(cmd) => {
                        let e = solve::external(cmd, &wcnf, args.external_timeout)?;
                        let _ = std::fs::remove_file(&wcnf);
                        Some(e)
                    }
                    None => None,
                };
                outln!("{}", solve::row(&case, &runs, ext.as_ref(), args.external_timeout))?;
            }
        }
    }
    outln!(
        "\nmedians of {} runs per row, each in its own process (peak MB = its VmHWM); decomposition off stops after {} s",
        args.runs, args.mono_timeout
    )?;
    Ok(())
}
