//! `gridlore show [RULES] [--set NAME=VALUE]...`: print the checked program
//! as the grounder sees it (parameters substituted, defaults spelt out).
//!
//! `gridlore show [--rules R] MAP --cell X,Y`: print the ground instances at
//! that cell, their formulas and their clauses with readable names.

use super::explain::parse_cell;
use super::outputs::{errln, out};
use super::program::{ProgramArgs, RulesArgs};
use gridlore::check;
use gridlore::derive::{check_size, compile_within};
use gridlore::format;
use gridlore::ground::Budget;
use gridlore::lower::encode::card::CardEncoding;
use gridlore::lower::names::cell_listing;
use gridlore::map::Cell;
use miette::miette;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The `.rules` file to print (built-in office rules when absent); with `--cell`, the map.
    file: Option<PathBuf>,
    /// With `--cell`: the rule program (built-in office rules when absent).
    #[arg(long, value_name = "FILE", requires = "cell")]
    rules: Option<PathBuf>,
    /// Show the ground instances at this cell of the map, `X,Y`, with their clauses.
    #[arg(long, value_name = "X,Y", value_parser = parse_cell)]
    cell: Option<(u32, u32)>,
    /// Cardinality encoding used for the clauses shown with `--cell`.
    #[arg(long, value_enum, default_value_t = CardEncoding::SeqCounter, requires = "cell")]
    encoding: CardEncoding,
    /// Override a parameter, e.g. `--set wall_len=7` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = super::program::parse_override)]
    overrides: Vec<(String, String)>,
    #[command(flatten)]
    memory: super::memory::MemoryArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    if let Some((x, y)) = args.cell {
        let map_path = args
            .file
            .ok_or_else(|| miette!(help = "gridlore show --rules R MAP --cell X,Y", "`--cell` needs a map"))?;
        let program = RulesArgs { rules: args.rules, overrides: args.overrides }.load()?;
        let map = format::read_categorical(&map_path)?;
        if x >= map.width() || y >= map.height() {
            return Err(miette!("cell ({x},{y}) is outside the {} × {} map", map.width(), map.height()));
        }
        let memory = Some(args.memory.limit());
        check_size(&map, memory).map_err(|e| miette::Report::new(*e))?;
        let (g, cnf) = compile_within(
            &program,
            &map,
            args.encoding,
            &Budget { deadline: gridlore::solve::Deadline::NONE, memory },
        )?;
        out!("{}", cell_listing(&program, &g, &cnf, Cell::new(x, y)))?;
        return Ok(());
    }
    let program = ProgramArgs { rules: args.file, overrides: args.overrides };
    let source = program.read()?;
    let checked = check::load(&source.name, &source.text, &program.overrides)?;
    for w in checked.warnings.iter().cloned() {
        errln!("{:?}", source.report(w));
    }
    out!("{}", checked.program)?;
    Ok(())
}
