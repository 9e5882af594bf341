//! What `check` and `show` share: the rules file argument (or the built-in
//! program) and `--set NAME=VALUE` overrides.

use miette::{miette, IntoDiagnostic, NamedSource, Report, WrapErr};
use std::path::PathBuf;

/// Where the rule program comes from, and the parameter overrides.
#[derive(clap::Args, Debug)]
pub struct ProgramArgs {
    /// The `.rules` file; without it, the built-in office rules (`gridlore rules` prints them).
    pub rules: Option<PathBuf>,
    /// Override a parameter, e.g. `--set wall_len=7` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    pub overrides: Vec<(String, String)>,
}

/// A rule program's text and the name it goes by in messages.
pub struct Source {
    pub name: String,
    pub text: String,
}

impl ProgramArgs {
    pub fn read(&self) -> miette::Result<Source> {
        match &self.rules {
            None => Ok(Source { name: "office.rules (built in)".into(), text: gridlore::OFFICE_RULES.to_string() }),
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .into_diagnostic()
                    .wrap_err_with(|| format!("cannot read rules file `{}`", path.display()))?;
                Ok(Source { name: path.display().to_string(), text })
            }
        }
    }
}

impl Source {
    /// A report of `diagnostic` with this source attached.
    pub fn report(&self, diagnostic: impl miette::Diagnostic + Send + Sync + 'static) -> Report {
        Report::new(diagnostic).with_source_code(NamedSource::new(&self.name, self.text.clone()))
    }
}

fn parse_override(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((name, value)) if !name.trim().is_empty() => Ok((name.trim().to_string(), value.trim().to_string())),
        _ => Err(format!("expected NAME=VALUE, found `{text}`")),
    }
}

/// An error for a failed `--format json` run, whose details went to stdout.
pub fn failed(name: &str, errors: usize) -> Report {
    miette!("`{name}` has {errors} error{}", if errors == 1 { "" } else { "s" })
}
