//! `gridlore check [RULES] [--format human|json] [--set NAME=VALUE]...`:
//! parse and check a rule program, reporting every error and warning.

use super::outputs::{errln, outln};
use super::program::{failed, ProgramArgs};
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
    let source = args.program.read()?;
    let overrides = &args.program.overrides;
    if args.format == Format::Human {
        let checked = check::load(&source.name, &source.text, overrides)?;
        for w in checked.warnings.iter().cloned() {
            errln!("{:?}", source.report(w));
        }
        let p = &checked.program;
        outln!(
            "{}: {} rules, {} parameters, {} stencils, {} warnings",
            source.name,
            p.rules.len(),
            p.params.len(),
            p.stencils.len(),
            checked.warnings.len()
        )?;
        return Ok(());
    }
    let outcome = check::analyse(&source.text, overrides);
    let (diagnostics, errors, warnings) = match &outcome {
        Ok(checked) => {
            let records: Vec<Record> = checked.warnings.iter().map(|w| Record::new(w, &source.text)).collect();
            let n = records.len();
            (records, 0, n)
        }
        Err(failure) => {
            let records: Vec<Record> =
                failure.diagnostics().into_iter().map(|d| Record::new(d, &source.text)).collect();
            let n = records.len();
            (records, n, 0)
        }
    };
    let doc = JsonReport { file: &source.name, errors, warnings, diagnostics };
    let text = serde_json::to_string_pretty(&doc).map_err(|e| miette::miette!("cannot write the JSON report: {e}"))?;
    outln!("{text}")?;
    if errors > 0 {
        return Err(failed(&source.name, errors));
    }
    Ok(())
}
