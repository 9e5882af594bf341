//! `gridlore show [RULES] [--set NAME=VALUE]...`: print the checked program
//! as the grounder sees it (parameters substituted, defaults spelt out), and
//! last, as a comment, its reach: how far from its anchor an instance reads.
//!
//! `gridlore show [--rules R] MAP --cell X,Y`: print the ground instances at
//! that cell, their formulas and their clauses with readable names.
//!
//! `gridlore show [--rules R] MAP`: the instances of each rule over the map,
//! and for region rules the components too large to be regions.

use super::explain::parse_cell;
use super::outputs::out;
use super::program::{ProgramArgs, RulesArgs};
use gridlore::check;
use gridlore::derive::{check_size, compile_within};
use gridlore::ground::Budget;
use gridlore::lower::encode::card::CardEncoding;
use gridlore::lower::names::cell_listing;
use gridlore::map::Cell;
use miette::miette;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The `.rules` file to print (built-in office rules when absent), or a map
    /// (any other extension): its instances per rule, or with `--cell` at one cell.
    file: Option<PathBuf>,
    /// With a map: the rule program, repeatable (built-in office rules when absent).
    #[arg(long, value_name = "FILE")]
    rules: Vec<PathBuf>,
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
        let (map, evidence) = super::mapfile::read_fused(&map_path)?;
        if x >= map.width() || y >= map.height() {
            return Err(miette!("cell ({x},{y}) is outside the {} × {} map", map.width(), map.height()));
        }
        let (g, cnf) = compile_map(&program, (&map, evidence.as_ref()), args.encoding, &args.memory)?;
        out!("{}", cell_listing(&program, &g, &cnf, Cell::new(x, y)))?;
        return Ok(());
    }
    if let Some(map_path) = args.file.as_ref().filter(|f| f.extension().is_none_or(|e| e != "rules")) {
        let program = RulesArgs { rules: args.rules, overrides: args.overrides }.load()?;
        let (map, evidence) = super::mapfile::read_fused(map_path)?;
        let (g, _) = compile_map(&program, (&map, evidence.as_ref()), args.encoding, &args.memory)?;
        out!("{}", instances_report(&program, &map, &g))?;
        return Ok(());
    }
    if !args.rules.is_empty() {
        return Err(miette!(
            help = "gridlore show RULES prints a program; gridlore show --rules RULES MAP reports it over a map",
            "`--rules` needs a map"
        ));
    }
    let program = ProgramArgs { rules: args.file.into_iter().collect(), overrides: args.overrides };
    let checked = check::load_roots(&program.roots()?, &program.overrides)?;
    super::program::warn(&checked);
    out!("{}", checked.program)?;
    out!("\n{}\n", checked.program.reach_comment())?;
    Ok(())
}

/// Grounds and lowers `program` over `map` (with its masses, if any) within the memory limit, without a deadline.
fn compile_map(
    program: &gridlore::ir::Program,
    (map, evidence): (&gridlore::map::CategoricalMap, Option<&gridlore::map::evidence::Evidence>),
    encoding: CardEncoding,
    memory: &super::memory::MemoryArgs,
) -> miette::Result<(gridlore::ground::Grounding, gridlore::cnf::WeightedCnf)> {
    let memory = Some(memory.limit());
    check_size(map, memory).map_err(|e| miette::Report::new(*e))?;
    Ok(compile_within(program, map, evidence, encoding, &Budget { deadline: gridlore::solve::Deadline::NONE, memory })?)
}

/// Instances per rule over a map; for a region rule, how many components were
/// too large to be regions.
fn instances_report(
    program: &gridlore::ir::Program,
    map: &gridlore::map::CategoricalMap,
    g: &gridlore::ground::Grounding,
) -> String {
    use std::fmt::Write as _;
    let counts = g.counts_per_rule(program.rules.len());
    let uncertain = map.cells().iter().filter(|s| s.is_uncertain()).count();
    let mut text = format!("{} × {} cells, {uncertain} uncertain\n", map.width(), map.height());
    for (rule, n) in program.rules.iter().zip(counts) {
        let _ = write!(text, "rule {}: {n} instances", rule.name);
        if let Some(each) = &rule.each {
            let found = gridlore::ground::regions::find(map, &each.regions);
            let _ = write!(text, ", {} regions of at most {} cells", found.regions.len(), each.regions.max);
            if !found.too_large.is_empty() {
                let mut sizes = found.too_large.clone();
                sizes.sort_unstable_by(|a, b| b.cmp(a));
                let listed: Vec<String> = sizes.iter().take(10).map(u64::to_string).collect();
                let more = if sizes.len() > 10 { ", ..." } else { "" };
                let (n, what) = match sizes.len() {
                    1 => (1, "larger component has"),
                    n => (n, "larger components have"),
                };
                let _ = write!(text, "; {n} {what} no instance (cells: {}{more})", listed.join(", "));
            }
        }
        text.push('\n');
    }
    text
}
