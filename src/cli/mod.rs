//! Command-line parsing and dispatch. Each command lives in its own file and
//! returns `miette::Result`; errors are printed here with exit code 1
//! (clap's usage errors exit with 2).

use clap::{CommandFactory, Parser, Subcommand};
use outputs::errln;
use std::process::ExitCode;

mod align;
mod baseline;
mod bench;
mod check;
mod compile;
mod convert;
mod demo;
mod eval;
mod explain;
mod fit;
mod fmt;
mod frame_args;
mod fuse;
mod generate;
mod info;
mod lsp;
mod map_log;
mod mapfile;
mod maxsat;
mod memory;
mod outputs;
mod program;
mod progress;
mod render;
mod replay;
mod rules;
mod sensor_args;
mod serve;
mod show;
mod signals;
mod simulate;
mod solve;
mod solve_bag;
mod solve_tiled;
mod test;

#[derive(Parser)]
#[command(
    name = "gridlore",
    version,
    about = "Expert rules over evidential occupancy grid maps, solved exactly by MaxSAT"
)]
struct Cli {
    /// Without a command: solve the shipped example map with the paper's rules.
    #[command(subcommand)]
    command: Option<Command>,
    /// What a ROS map's cells observed between free_thresh and occupied_thresh become (not
    /// map_saver's unknown grey): conflict, for the rules to settle, or unknown as map_server's
    /// trinary mode has it
    #[arg(long, global = true, value_enum, default_value_t = AmbiguousArg::Conflict, value_name = "STATE")]
    ambiguous: AmbiguousArg,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum AmbiguousArg {
    Conflict,
    Unknown,
}

#[derive(Subcommand)]
enum Command {
    /// Derive a map: the rules' exact MaxSAT optimum over a fused map.
    Solve(solve::Args),
    /// Write the weighted CNF of rules over a map, for any MaxSAT solver.
    Compile(compile::Args),
    /// Solve any WCNF file with gridlore's exact MaxSAT solver (MaxSAT Evaluation output).
    Maxsat(maxsat::Args),
    /// Why a cell of the derived map has its state (or, with --all, every changed cell).
    Explain(explain::Args),
    /// Print the built-in rule program (the paper's four office rules).
    Rules(rules::Args),
    /// Check a rule program and report every error and warning.
    Check(check::Args),
    /// Print a checked rule program as the grounder sees it.
    Show(show::Args),
    /// Lay out rules files in the canonical layout, in place (`-`: standard input to standard
    /// output); with --check, write nothing and print a diff for each file not laid out so.
    Fmt(fmt::Args),
    /// Serve the Language Server Protocol over standard input and output, for editors: diagnostics,
    /// hover, go to definition, references, completion, formatting and symbols of `.rules` files.
    Lsp(lsp::Args),
    /// The playground: a local web page to edit rules with live diagnostics, pick or upload a map,
    /// solve it and see each cell's explanation. It listens on 127.0.0.1 (this machine only) unless
    /// --host says otherwise, and refuses maps above --max-cells.
    Serve(serve::Args),
    /// Run a rule file's tests: derive maps and check their `; expect` lines.
    Test(test::Args),
    /// Fuse mass maps with the conjunctive rule: `fuse A.npy B.npy -o F.npy`.
    Fuse(fuse::Args),
    /// Convert any map between formats (.map, .png, .yaml, .npy); a mass map is categorized (largest mass wins).
    #[command(visible_alias = "categorize")]
    Convert(convert::Args),
    /// Draw a categorical or mass map as a PNG picture.
    Render(render::Args),
    /// Print a map's size and the fractions of its cell states.
    Info(info::Args),
    /// Quality criteria of a derived map against the ground truth (CorD, ACC, ...).
    Eval(eval::Args),
    /// The paper's baseline filter: each uncertain cell takes its neighbours' majority state.
    Baseline(baseline::Args),
    /// Learn the ranged parameters of a rule program from maps with ground truth (exact derivations);
    /// without --rules, the office rules with the ranges of rules/office-fit.rules.
    Fit(fit::Args),
    /// Run a benchmark.
    Bench(bench::Args),
    /// Build the evidential map of a CARMEN laser log with known poses.
    MapLog(map_log::Args),
    /// Map a CARMEN laser log scan by scan and derive the rules again after every N scans
    /// (only what the new scans reach), writing each frame's derived map and the update latency.
    Replay(replay::Args),
    /// Simulate a robot in a floor plan: its evidential map and the ground truth.
    Simulate(simulate::Args),
    /// Generate a synthetic office map of any size with Intel-like uncertainty (and its ground truth),
    /// for scale tests: `generate --size 20000x20000 -o office.npy` (a `.npy` gets uint8 state codes).
    Generate(generate::Args),
    /// Align a floor plan to a map: the estimated ground truth in the map's frame.
    Align(align::Args),
    /// Print a shell completion script: `gridlore completions bash > /etc/bash_completion.d/gridlore`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff): `gridlore man | man -l -`.
    Man,
}

pub fn main() -> ExitCode {
    // Handlers first, so that a signal during argument parsing already cleans up and exits 130/143.
    signals::install();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return parse_failure(e),
    };
    let ambiguous = match cli.ambiguous {
        AmbiguousArg::Conflict => gridlore::format::ros::Ambiguous::Conflict,
        AmbiguousArg::Unknown => gridlore::format::ros::Ambiguous::Unknown,
    };
    // A picture whose decoding needs more than the memory available is refused from its header (instead of an
    // abort when the allocation fails).
    let max_decode_bytes = Some(gridlore::ground::limit::available_memory());
    mapfile::set_read_options(gridlore::format::ReadOptions { ambiguous, max_decode_bytes, max_cells: None });
    let Some(command) = cli.command else {
        return finish(demo::run());
    };
    // A command's output files are one transaction: renamed over their targets only once all are written. Not for
    // the commands that serve, stream updates, or read their own outputs back as they go.
    let batch = match &command {
        Command::Serve(_) | Command::Lsp(_) | Command::Replay(_) | Command::Bench(_) => None,
        _ => gridlore::format::output::Batch::begin(),
    };
    let result = match command {
        Command::Solve(args) => solve::run(args),
        Command::Compile(args) => compile::run(args),
        Command::Maxsat(args) => maxsat::run(args),
        Command::Explain(args) => explain::run(args),
        Command::Rules(args) => rules::run(args),
        Command::Check(args) => check::run(args),
        Command::Show(args) => show::run(args),
        Command::Fmt(args) => fmt::run(args),
        // Its exit code is the protocol's (0 after `shutdown`, 1 without), not an error's.
        Command::Lsp(args) => match lsp::run(args) {
            Ok(code) => return code,
            Err(report) => Err(report),
        },
        Command::Serve(args) => serve::run(args),
        Command::Test(args) => test::run(args),
        Command::Fuse(args) => fuse::run(args),
        Command::Convert(args) => convert::run(args),
        Command::Render(args) => render::run(args),
        Command::Info(args) => info::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Baseline(args) => baseline::run(args),
        Command::Fit(args) => fit::run(args),
        Command::Bench(args) => bench::run(args),
        Command::MapLog(args) => map_log::run(args),
        Command::Replay(args) => replay::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Generate(args) => generate::run(args),
        Command::Align(args) => align::run(args),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "gridlore", &mut script);
            outputs::print_stdout(&String::from_utf8_lossy(&script))
        }
        Command::Man => {
            let mut page = Vec::new();
            match clap_mangen::Man::new(Cli::command()).render(&mut page) {
                Ok(()) => outputs::print_stdout(&String::from_utf8_lossy(&page)),
                Err(e) => Err(miette::miette!("cannot render the manual page: {e}")),
            }
        }
    };
    let result = match (result, batch) {
        (Ok(()), Some(batch)) => {
            batch.commit().map_err(|(path, e)| miette::miette!("cannot write `{}`: {e}", path.display()))
        }
        // Dropped: the files of a failed command are removed, and every earlier output is left as it was.
        (result, _) => result,
    };
    finish(result)
}

/// Help and version go to standard output (exit 0, or 1 when it cannot take
/// them), usage errors to standard error (exit 2), as `Cli::parse` would,
/// but without ignoring a failed write.
fn parse_failure(e: clap::Error) -> ExitCode {
    let printed = e.print();
    if e.use_stderr() {
        return ExitCode::from(2);
    }
    match printed {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            errln!("cannot write to standard output: {error}");
            ExitCode::from(1)
        }
    }
}

fn finish(result: miette::Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            errln!("{report:?}");
            ExitCode::from(1)
        }
    }
}
