//! `gridlore bench`: measurements users can run on their own machine. The
//! benchmarks are [`gridlore::bench`]; here are their arguments and printing.

use super::outputs::{errln, out};
/// `--set NAME=VALUE` of the benchmarks, parsed like every other command's.
use super::program::parse_override;
use gridlore::bench::real::Bench;
use gridlore::check::CheckWarning;
use miette::IntoDiagnostic;
use std::path::Path;

mod basic;
mod derive_run;
mod fit;
mod intel;
mod io;
mod live;
mod office;
pub(super) mod reveal;
mod solve;
mod solve_run;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(clap::Subcommand)]
enum What {
    /// Load, fuse, categorize and write a generated size × size mass map,
    /// against a plain read of the same file.
    Io(io::Args),
    /// 15 × 15 office structures with 5 %, 15 % and 25 % seeded uncertainty:
    /// the baseline (BL) and the rules (BK, wall window half the grid width) on every map, as the paper's Table 2.
    Basic(basic::Args),
    /// The simulated office map with known ground truth: the baseline and
    /// C1_a..C5_a, C1_b..C5_b (wall window 12 %..2 % of the width), as the paper's Table 3.
    Office(office::Args),
    /// The Intel Research Lab map with a ground truth estimated from its floor
    /// plan: the baseline and C1..C5 (wall window 4 %..1 % of the width), as the paper's Table 4.
    Intel(intel::Args),
    /// `gridlore fit` on maps it never saw: each simulated floor plan left out in turn (fit on the others,
    /// score it with the defaults, the fitted values and the baseline), then the Intel map.
    Fit(fit::Args),
    /// Real logs without ground truth: each log mapped whole and thinned (every k-th scan, its first part, every
    /// k-th beam) on one grid; the programs and both filters derive the thinned map, judged on the cells the thinned
    /// map left uncertain and the whole log observes.
    Reveal(reveal::Args),
    /// Solver scaling: generated office maps of 100² to 569 × 567 cells (38 % uncertain, like the Intel map),
    /// time and peak memory per stage, decomposition on and off, optionally against an external MaxSAT solver.
    Solve(solve::Args),
    /// Live re-derivation: random square regions of a map changed to random states, each update derived again
    /// by a session (only what it reaches), its latency against a whole derivation of the same map.
    Live(live::Args),
    /// One measured run of `bench solve`, in a child process so that its peak memory is its own.
    #[command(hide = true)]
    SolveRun(solve_run::Args),
    /// One derivation of `bench office` / `bench intel`, in a child process so that its peak memory is its own.
    #[command(hide = true)]
    DeriveRun(derive_run::Args),
}

pub fn run(args: Args) -> miette::Result<()> {
    match args.what {
        What::Io(a) => io::run(a),
        What::Basic(a) => basic::run(a),
        What::Office(a) => office::run(a),
        What::Intel(a) => intel::run(a),
        What::Fit(a) => fit::run(a),
        What::Reveal(a) => reveal::run(a),
        What::Solve(a) => solve::run(a),
        What::Live(a) => live::run(a),
        What::SolveRun(a) => solve_run::run(a),
        What::DeriveRun(a) => derive_run::run(a),
    }
}

/// The checker's warnings about the benchmarks' overrides, one line each.
fn print_check_warnings(warnings: &[CheckWarning]) {
    for w in warnings {
        errln!("warning: {w}");
    }
}

/// What `bench office` and `bench intel` share: the baseline and every
/// configuration in child processes, the table on stdout, the files in `out`.
/// `inputs` are the files the benchmark read; none of them is overwritten.
fn real_bench(bench: &Bench, out: Option<&Path>, inputs: &[&Path]) -> miette::Result<()> {
    if let Some(dir) = out {
        bench.check_out(dir, inputs)?;
    }
    let methods = bench.methods(&std::env::current_exe().into_diagnostic()?)?;
    print_check_warnings(&methods.warnings);
    let progress = super::progress::bar(methods.methods.len() as u64, "{bar:30} {pos}/{len} runs, now {msg} {elapsed}");
    let runs = bench.run(&methods, |name| {
        progress.set_message(name.to_owned());
        progress.inc(1);
    })?;
    progress.finish_and_clear();
    let text = bench.report(&runs);
    out!("{text}")?;
    if let Some(dir) = out {
        let written = bench.write(dir, &runs, &text)?;
        errln!("wrote {} files to `{}`", written.len(), dir.display());
    }
    Ok(())
}
