//! `gridlore bench solve`: solver scaling ([`gridlore::bench::solve`]).

use crate::cli::outputs::{errln, outln};
use gridlore::bench::solve::{self, Peer, SolveBenchError, SolveCase, Verdict, HEADER};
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
    /// Worker threads of gridlore's solves, one row each (0: one per core); the runs of the
    /// thread counts alternate, and the first count is the base of the ratios and the count of
    /// the runs with decomposition off.
    #[arg(long, value_delimiter = ',', default_value = "0")]
    threads: Vec<usize>,
    /// Tile sides to derive with, one row each (0: the whole map at once), alternating like the
    /// thread counts; rows are per thread count and tile side, the first pair the base of the ratios.
    #[arg(long, value_delimiter = ',', default_value = "0")]
    tiles: Vec<u32>,
    /// Skip the runs with decomposition off.
    #[arg(long)]
    no_mono: bool,
    /// An external exact MaxSAT solver ("peer"), run as `CMD FILE.wcnf` on the exported WCNF (old
    /// `p wcnf` format); it must print its optimum as a line `o COST` and `s OPTIMUM FOUND`, and exit
    /// 0 (or any code after `s OPTIMUM FOUND`, as MaxSAT Evaluation solvers exit 30). `NAME=CMD` names its rows;
    /// a plain `CMD` is named after its first word. Repeat it for several peers: each gets a row
    /// after gridlore's on every map, and an optimum other than gridlore's fails the bench.
    #[arg(long, value_name = "NAME=CMD")]
    external: Vec<String>,
    /// Seconds one run of a peer may take. A peer is run again (up to --runs times) only while its
    /// runs on the map took less than this in all; after a timeout it is skipped on maps of as many
    /// cells or more with the same wall_len.
    #[arg(long, default_value_t = 600.0)]
    external_timeout: f64,
}

pub fn run(args: Args) -> miette::Result<()> {
    if args.runs == 0 {
        return Err(miette!("--runs must be at least 1"));
    }
    if args.threads.is_empty() || args.tiles.is_empty() {
        return Err(miette!("--threads and --tiles need at least one value each"));
    }
    let mono_timeout = crate::cli::solve::timeout_of("--mono-timeout", Some(args.mono_timeout))?;
    let sizes: Vec<(u32, u32)> = args.sizes.iter().map(|s| solve::parse_size(s)).collect::<Result<_, _>>()?;
    let peers: Vec<Peer> = args.external.iter().map(|s| Peer::parse(s)).collect::<Result<_, _>>()?;
    solve::check_names(&peers)?;
    if !peers.is_empty() && !args.tiles.contains(&0) {
        return Err(miette!("peers solve the whole map's WCNF: add 0 to --tiles"));
    }
    let exe = std::env::current_exe().into_diagnostic()?;
    // Removed however the run ends, signals included.
    let scratch = ScratchDir::new_in(&std::env::temp_dir(), "gridlore-bench-solve").into_diagnostic()?;
    // Per peer and wall_len: the smallest map it timed out on.
    let mut timed_out: Vec<Vec<(u32, (u32, u32))>> = vec![Vec::new(); peers.len()];
    let mut differs = Vec::new();
    let mut failed = Vec::new();
    outln!("{HEADER}")?;
    for &(width, height) in &sizes {
        for &wall_len in &args.wall_len {
            let case = |decompose: bool, threads: usize, tile: u32| SolveCase {
                width,
                height,
                wall_len,
                seed: 1,
                decompose,
                timeout: if decompose { None } else { mono_timeout },
                backend: gridlore::solve::sat::Backend::default(),
                threads,
                tile,
            };
            let configs: Vec<(usize, u32)> =
                args.threads.iter().flat_map(|&t| args.tiles.iter().map(move |&tile| (t, tile))).collect();
            let wcnf = scratch.path().join(format!("{width}x{height}_{wall_len}.wcnf"));
            let first = args.threads[0];
            let on = case(true, first, 0);
            // Run i of every configuration before run i + 1 of any, so that a busy machine slows them alike.
            let mut by_config: Vec<Vec<solve::Measured>> = vec![Vec::new(); configs.len()];
            for i in 0..args.runs {
                for (c, &(threads, tile)) in configs.iter().enumerate() {
                    // The WCNF comes from a whole-map run: tiles have no whole CNF.
                    let wcnf = (!peers.is_empty() && i == 0 && tile == 0 && threads == first).then_some(wcnf.as_path());
                    by_config[c].push(solve::run_child(&exe, &case(true, threads, tile), wcnf)?);
                }
            }
            let base = solve::base_of(&by_config[0]);
            for (runs, &(threads, tile)) in by_config.iter().zip(&configs) {
                outln!("{}", solve::row(&case(true, threads, tile), runs, base))?;
            }
            let whole = configs.iter().position(|&(t, tile)| t == first && tile == 0).unwrap_or(0);
            let runs = &by_config[whole];
            if !args.no_mono {
                let off = case(false, first, 0);
                let mono: Vec<solve::Measured> =
                    (0..args.runs).map(|_| solve::run_child(&exe, &off, None)).collect::<Result<_, _>>()?;
                outln!("{}", solve::row(&off, &mono, base))?;
            }
            let ours = &runs[0];
            let cells = u64::from(width) * u64::from(height);
            for (peer, timeouts) in peers.iter().zip(&mut timed_out) {
                let skipped = timeouts
                    .iter()
                    .find(|&&(l, (w, h))| l == wall_len && u64::from(w) * u64::from(h) <= cells)
                    .map(|&(_, size)| size);
                let ext = match skipped {
                    Some(_) => Vec::new(),
                    None => solve::external_runs(&peer.command, &wcnf, args.external_timeout, args.runs)?,
                };
                let verdict = solve::verdict(ours, &ext, skipped);
                let at = format!("{} on {width}×{height}, wall_len {wall_len}", peer.name);
                match &verdict {
                    Verdict::TimedOut => timeouts.push((wall_len, (width, height))),
                    Verdict::Differs { theirs, ours } => {
                        errln!("error: {at}: optimum {theirs}, gridlore's {ours}: an exactness disagreement");
                        differs.push(format!("{at}: {theirs} against {ours}"));
                    }
                    Verdict::Failed { .. } | Verdict::NoCost | Verdict::NotProven { .. } => {
                        errln!("warning: {at} proved no optimum (its own messages are above)");
                        failed.push(at);
                    }
                    Verdict::Agrees | Verdict::OursUnproven | Verdict::Skipped { .. } => {}
                }
                outln!("{}", solve::peer_row(&on, ours, base, &peer.name, &ext, &verdict, args.external_timeout))?;
            }
            let _ = std::fs::remove_file(&wcnf);
        }
    }
    outln!(
        "\nmedians of {} runs per row, each in its own process (peak MB = its VmHWM; cpu s = user + system CPU seconds); decomposition off stops after {} s",
        args.runs, args.mono_timeout
    )?;
    if !peers.is_empty() {
        outln!(
            "peers: each run of `CMD FILE.wcnf` timed from start to exit (interpreter start and reading the file included), at most {} s, repeated while its runs took less in all; × time and × cpu are over gridlore's row with decomposition on",
            args.external_timeout
        )?;
    }
    if !failed.is_empty() {
        errln!("warning: {} peer row(s) without a proven optimum: {}", failed.len(), failed.join("; "));
    }
    if !differs.is_empty() {
        return Err(SolveBenchError::Differs(differs).into());
    }
    Ok(())
}
