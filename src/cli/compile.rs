//! `gridlore compile`: the weighted CNF of rules over a map, for any MaxSAT solver.

use super::memory::MemoryArgs;
use super::outputs::ensure_outputs;
use super::outputs::outln;
use super::program::RulesArgs;
use gridlore::derive::{check_size, compile_within};
use gridlore::format::output::{write_atomically, write_together, Writer};
use gridlore::format::wcnf::{write_wcnf, Names, WcnfFormat};
use gridlore::ground::Budget;
use gridlore::lower::encode::card::CardEncoding;
use miette::{IntoDiagnostic, WrapErr};
use std::fs::File;
use std::io::{BufWriter, Write};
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
    inputs.extend(args.rules.paths());
    let mut outputs: Vec<&Path> = vec![&args.output];
    outputs.extend(args.names.as_deref());
    ensure_outputs(&outputs, &inputs)?;
    let (map, evidence) = super::mapfile::read_fused(&args.map)?;
    let memory = Some(args.memory.limit());
    check_size(&map, memory).map_err(|e| miette::Report::new(*e))?;
    let (g, cnf) = compile_within(
        &program,
        &map,
        evidence.as_ref(),
        args.encoding,
        &Budget { deadline: gridlore::solve::Deadline::NONE, memory },
    )?;
    let wrote = |path: &Path| format!("cannot write `{}`", path.display());
    match &args.names {
        Some(names_path) => {
            // The names are collected while the WCNF streams out; both files are renamed together.
            let names = std::cell::RefCell::new(Vec::new());
            let files: Vec<(&Path, Writer<'_>)> = vec![
                (
                    &args.output,
                    Box::new(|w: &mut BufWriter<File>| {
                        write_wcnf(w, &program, &g, &cnf, args.format, Names::File(&mut *names.borrow_mut()))
                    }),
                ),
                (names_path, Box::new(|w: &mut BufWriter<File>| w.write_all(&names.borrow()))),
            ];
            write_together(files).map_err(|(path, e)| miette::miette!("{}: {e}", wrote(&path)))?;
        }
        None => write_atomically(&args.output, |w| write_wcnf(w, &program, &g, &cnf, args.format, Names::Comments))
            .into_diagnostic()
            .wrap_err_with(|| wrote(&args.output))?,
    }
    outln!("{}: {} × {} cells", args.map.display(), map.width(), map.height())?;
    outln!("{:<14} {:>10}", "rule", "instances")?;
    for (r, n) in program.rules.iter().zip(g.counts_per_rule(program.rules.len())) {
        outln!("{:<14} {:>10}", r.name, n)?;
    }
    outln!(
        "{} variables, {} hard clauses, {} soft clauses, offset {} ({})",
        cnf.n_vars,
        cnf.hard.len(),
        cnf.soft.len(),
        cnf.offset,
        args.encoding.encoder().name()
    )?;
    outln!("wrote {}", args.output.display())?;
    Ok(())
}
