//! `gridlore check [RULES] [--format human|json] [--set NAME=VALUE]...`:
//! parse and check a rule program, reporting every error and warning.

use super::outputs::outln;
use super::program::{failed, names, warn, ProgramArgs};
use gridlore::check::{self, report::Record};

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

/// The JSON document of `--format json`: stable field names, diagnostics in source order.
#[derive(serde::Serialize)]
struct JsonReport<'a> {
    file: &'a str,
    errors: usize,
    warnings: usize,
    diagnostics: Vec<Record>,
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
        return Ok(());
    }
    let (sources, outcome) = check::analyse_roots(&roots, overrides);
    let (diagnostics, errors, warnings) = match &outcome {
        Ok(checked) => {
            let records: Vec<Record> = checked.warnings.iter().map(|w| Record::new(w, &sources)).collect();
            let n = records.len();
            (records, 0, n)
        }
        Err(failure) => {
            let records: Vec<Record> = failure.diagnostics().into_iter().map(|d| Record::new(d, &sources)).collect();
            let n = records.len();
            (records, n, 0)
        }
    };
    let doc = JsonReport { file: &name, errors, warnings, diagnostics };
    let text = serde_json::to_string(&doc).map_err(|e| miette::miette!("cannot write the JSON report: {e}"))?;
    outln!("{text}")?;
    if errors > 0 {
        return Err(failed(&name, errors));
    }
    Ok(())
}
