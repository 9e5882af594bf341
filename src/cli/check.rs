//! `gridlore check [RULES] [--format human|json] [--set NAME=VALUE]...`:
//! parse and check a rule program, reporting every error and warning.

use super::outputs::outln;
use super::program::{failed, names, warn, ProgramArgs};
use gridlore::check::{self, report};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    program: ProgramArgs,
    /// How to print diagnostics: `human` (rendered with the source) or `json`.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    format: Format,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Human,
    Json,
}

/// How far the program reads from an anchor, and whether it can be derived tile by tile.
fn reach_line(p: &gridlore::ir::Program) -> String {
    match p.reach().radius() {
        Some(r) => format!(
            "reach: {r} cells from an anchor (a tile of `solve --tile` reads {} cells around its core)",
            3 * r + gridlore::tile::plan::MARGIN
        ),
        None => {
            let rule = p.rules.iter().find(|r| r.reach(p).radius().is_none()).map_or("", |r| r.name.as_str());
            format!(
                "reach: unbounded: rule `{rule}` ranges over regions, which may extend anywhere, \
                 so the program cannot be derived tile by tile (--tile)"
            )
        }
    }
}

pub fn run(args: Args) -> miette::Result<()> {
    let roots = args.program.roots()?;
    let name = names(&roots);
    let overrides = &args.program.overrides;
    if args.format == Format::Human {
        let checked = check::load_roots(&roots, overrides)?;
        warn(&checked);
        let p = &checked.program;
        outln!(
            "{}: {} rules, {} parameters, {} stencils, {} warnings",
            name,
            p.rules.len(),
            p.params.len(),
            p.stencils.len(),
            checked.warnings.len()
        )?;
        outln!("{}", reach_line(p))?;
        return Ok(());
    }
    let (doc, _) = report::analyse(&roots, overrides);
    let errors = doc.errors;
    let text = serde_json::to_string(&doc).map_err(|e| miette::miette!("cannot write the JSON report: {e}"))?;
    outln!("{text}")?;
    if errors > 0 {
        return Err(failed(&name, errors));
    }
    Ok(())
}
