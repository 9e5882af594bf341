//! `gridlore explain`: why a cell of the derived map has its state.

use super::outputs::{ensure_outputs, prefixed};
use super::outputs::{out, outln};
use super::program::RulesArgs;
use super::solve::{with_spinner, SolverArgs};
use gridlore::derive::run as run_pipeline;
use gridlore::explain::reasons::Reasoner;
use gridlore::explain::text::{cell_text, why_not_text};
use gridlore::explain::{decisions, explain_cell};
use gridlore::format::output::{bytes_writer, write_together};
use gridlore::map::Cell;
use gridlore::render::decisions::{decision_image, decision_legend, rule_colour};
use gridlore::render::legend;
use miette::{miette, IntoDiagnostic};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    rules: RulesArgs,
    /// The fused map (any map format).
    map: PathBuf,
    /// The cell to explain, `X,Y` (x to the right, y up, (0,0) bottom-left).
    #[arg(long, value_name = "X,Y", value_parser = parse_cell, required_unless_present = "all")]
    cell: Option<(u32, u32)>,
    /// Explain every changed cell: write `PREFIX.json` (the deciding rule per cell) and `PREFIX.png` (cells coloured by rule).
    #[arg(long, value_name = "PREFIX", conflicts_with = "cell")]
    all: Option<PathBuf>,
    /// Pixels per cell side in `PREFIX.png` (with `--all`).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64), requires = "all")]
    scale: u32,
    /// Say why RULE does not hold (or has no instance) at the cell: the scope, the region, the guard of
    /// every window on the fused map, or the body on the derived map, with the counts each test needs.
    #[arg(long, value_name = "RULE", requires = "cell")]
    why_not: Option<String>,
    /// Print the explanation as JSON.
    #[arg(long)]
    json: bool,
    /// The keep cost at which a changed cell's state gets mass 3/4 (as `solve --mass-scale`).
    #[arg(long, value_name = "K", default_value_t = gridlore::explain::strength::DEFAULT_MASS_SCALE)]
    mass_scale: u64,
    #[command(flatten)]
    solver: SolverArgs,
}

pub fn parse_cell(text: &str) -> Result<(u32, u32), String> {
    let (x, y) = text.split_once(',').ok_or_else(|| format!("expected X,Y, found `{text}`"))?;
    let num = |s: &str| s.trim().parse::<u32>().map_err(|_| format!("`{}` is not a cell coordinate", s.trim()));
    Ok((num(x)?, num(y)?))
}

pub fn run(args: Args) -> miette::Result<()> {
    let program = args.rules.load()?;
    // The outputs are checked before the work.
    let all_paths = match &args.all {
        Some(prefix) => {
            let paths = prefixed(prefix, &["json", "png"])?;
            let mut inputs: Vec<&Path> = vec![&args.map];
            inputs.extend(args.rules.paths());
            ensure_outputs(&[&paths[0], &paths[1]], &inputs)?;
            Some(paths)
        }
        None => None,
    };
    let (map, evidence) = super::mapfile::read_fused(&args.map)?;
    if all_paths.is_some() {
        super::render::ensure_drawable(map.width(), map.height(), args.scale)?;
    }
    let mut options = args.solver.options()?;
    options.evidence = evidence.map(std::sync::Arc::new);
    let run = with_spinner(&map, || run_pipeline(&program, &map, &options))?;
    if let Some(paths) = &all_paths {
        let (json_path, png_path) = (&paths[0], &paths[1]);
        let ds = decisions(&program, &map, &run);
        let text = serde_json::to_string_pretty(&ds).into_diagnostic()?;
        let names: Vec<&str> = program.rules.iter().map(|r| r.name.as_str()).collect();
        let picture = decision_image(&map, &ds, &names);
        let picture = image::imageops::resize(
            &picture,
            picture.width() * args.scale,
            picture.height() * args.scale,
            image::imageops::FilterType::Nearest,
        );
        let picture = legend::append(&picture, &decision_legend(&names), &[]);
        let mut png = Vec::new();
        picture.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).into_diagnostic()?;
        write_together(vec![
            (json_path.as_path(), bytes_writer(text.as_bytes())),
            (png_path.as_path(), bytes_writer(&png)),
        ])
        .map_err(|(path, e)| miette!("cannot write `{}`: {e}", path.display()))?;
        outln!("{} changed cells; wrote {} and {}", ds.len(), json_path.display(), png_path.display())?;
        for (i, name) in names.iter().enumerate() {
            let n = ds.iter().filter(|d| d.rule.as_deref() == Some(*name)).count();
            let [r, g, b] = rule_colour(i);
            outln!("  {name:<14} {n:>8} cells  colour #{r:02x}{g:02x}{b:02x}")?;
        }
        return Ok(());
    }
    let Some((x, y)) = args.cell else { return Err(miette!("give --cell X,Y or --all PREFIX")) };
    if x >= map.width() || y >= map.height() {
        return Err(miette!(
            help = format!(
                "the map is {} × {}: x in 0..{}, y in 0..{}",
                map.width(),
                map.height(),
                map.width(),
                map.height()
            ),
            "cell ({x},{y}) is outside the map"
        ));
    }
    if let Some(name) = &args.why_not {
        let Some(rule) = program.rules.iter().find(|r| &r.name == name) else {
            let names: Vec<&str> = program.rules.iter().map(|r| r.name.as_str()).collect();
            let hint = gridlore::diag::suggest::closest(name, names.iter().copied())
                .map_or(String::new(), |s| format!("did you mean `{s}`? "));
            return Err(miette!(help = format!("{hint}the rules are: {}", names.join(", ")), "no rule `{name}`"));
        };
        let reasoner = Reasoner {
            program: &program,
            fused: &map,
            assumed: &run.derivation.derived,
            evidence: options.evidence.as_deref(),
        };
        let verdict = reasoner.why_not(rule, Cell::new(x, y));
        if args.json {
            outln!("{}", serde_json::to_string(&verdict).into_diagnostic()?)?;
        } else {
            out!("{}", why_not_text(name, (x, y), &verdict))?;
        }
        return Ok(());
    }
    let report = explain_cell(&program, &map, &run, Cell::new(x, y), args.mass_scale);
    if args.json {
        outln!("{}", serde_json::to_string(&report).into_diagnostic()?)?;
    } else {
        out!("{}", cell_text(&report))?;
    }
    Ok(())
}
