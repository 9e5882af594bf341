//! `gridlore compile`: the weighted CNF of rules over a map, for any MaxSAT solver.

use super::memory::MemoryArgs;
use super::outputs::ensure_not_input;
use super::program::RulesArgs;
use gridlore::format;
use gridlore::lower::card::CardEncoding;
use gridlore::lower::wcnf::{write_wcnf, Names, WcnfFormat};
use gridlore::output::write_atomically;
use gridlore::pipeline::{check_size, compile};
use miette::{IntoDiagnostic, WrapErr};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    rules: RulesArgs,
    /// The fused map (any map format).
    map: PathBuf,
    /// The WCNF file to write.
    #[arg(short, long, value_name = "OUT.wcnf")]
    output: PathBuf,
    /// WCNF dialect: MaxSAT Evaluation 2022 (`h` lines) or the old `p wcnf` header.
    #[arg(long, value_enum, default_value_t = WcnfFormat::Wcnf)]
    format: WcnfFormat,
    /// Write variable names to this file (`N name` per line) instead of `c var` comments.
    #[arg(long, value_name = "FILE")]
    names: Option<PathBuf>,
    /// Cardinality encoding for count thresholds.
    #[arg(long, value_enum, default_value_t = CardEncoding::SeqCounter)]
    encoding: CardEncoding,
    #[command(flatten)]
    memory: MemoryArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    let program = args.rules.load()?;
    let mut inputs: Vec<&Path> = vec![&args.map];
    if let Some(r) = &args.rules.rules {
        inputs.push(r);
    }
    ensure_not_input(&args.output, &inputs)?;
    if let Some(n) = &args.names {
        ensure_not_input(n, &inputs)?;
    }
    let map = format::read_categorical(&args.map)?;
    check_size(&program, &map, Some(args.memory.limit())).map_err(|e| miette::Report::new(*e))?;
    let (g, cnf) = compile(&program, &map, args.encoding)?;
    let wrote = |path: &Path| format!("cannot write `{}`", path.display());
    match &args.names {
        Some(names_path) => {
            let mut names = Vec::new();
            write_atomically(&args.output, |w| write_wcnf(w, &program, &g, &cnf, args.format, Names::File(&mut names)))
                .into_diagnostic()
                .wrap_err_with(|| wrote(&args.output))?;
            write_atomically(names_path, |w| std::io::Write::write_all(w, &names))
                .into_diagnostic()
                .wrap_err_with(|| wrote(names_path))?;
        }
        None => write_atomically(&args.output, |w| write_wcnf(w, &program, &g, &cnf, args.format, Names::Comments))
            .into_diagnostic()
            .wrap_err_with(|| wrote(&args.output))?,
    }
    println!("{}: {} × {} cells", args.map.display(), map.width(), map.height());
    println!("{:<14} {:>10}", "rule", "instances");
    for (r, n) in program.rules.iter().zip(g.counts_per_rule(program.rules.len())) {
        println!("{:<14} {:>10}", r.name, n);
    }
    println!(
        "{} variables, {} hard clauses, {} soft clauses, offset {} ({})",
        cnf.n_vars,
        cnf.hard.len(),
        cnf.soft.len(),
        cnf.offset,
        args.encoding.encoder().name()
    );
    println!("wrote {}", args.output.display());
    Ok(())
}
