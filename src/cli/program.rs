//! Where a rule program comes from: a rules file (positional for `check` and
//! `show`, `--rules` for the commands that also take a map) or the built-in
//! office rules, plus `--set NAME=VALUE` overrides.

use super::outputs::errln;
use gridlore::check;
use gridlore::ir::Program;
use miette::{miette, IntoDiagnostic, NamedSource, Report, WrapErr};
use std::path::{Path, PathBuf};

/// For `check` and `show`: the rules file as the positional argument.
#[derive(clap::Args, Debug)]
pub struct ProgramArgs {
    /// The `.rules` file; without it, the built-in office rules (`gridlore rules` prints them).
    pub rules: Option<PathBuf>,
    /// Override a parameter, e.g. `--set wall_len=7` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    pub overrides: Vec<(String, String)>,
}

/// For commands that take a map: `--rules FILE`.
#[derive(clap::Args, Clone, Debug)]
pub struct RulesArgs {
    /// Rule program (`.rules`); the built-in office rules of the paper when absent.
    #[arg(long, value_name = "FILE")]
    pub rules: Option<PathBuf>,
    /// Override a parameter of the program, e.g. `--set wall_len=23` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    pub overrides: Vec<(String, String)>,
}

/// A rule program's text and the name it goes by in messages.
pub struct Source {
    pub name: String,
    pub text: String,
}

/// Reads a rules file, or the built-in program.
fn read_source(path: Option<&Path>) -> miette::Result<Source> {
    match path {
        None => Ok(Source { name: gridlore::OFFICE_RULES_NAME.into(), text: gridlore::OFFICE_RULES.to_string() }),
        Some(path) => {
            let bytes = std::fs::read(path)
                .into_diagnostic()
                .wrap_err_with(|| format!("cannot read rules file `{}`", path.display()))?;
            let mut text = String::from_utf8(bytes).map_err(|e| {
                let before = &e.as_bytes()[..e.utf8_error().valid_up_to()];
                let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
                let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
                let column = String::from_utf8_lossy(&before[line_start..]).chars().count() + 1;
                miette!(
                    help = "rules files must be UTF-8 (a UTF-8 byte order mark is fine)",
                    "rules file `{}`: line {line}, column {column} (byte offset {}): not UTF-8 text",
                    path.display(),
                    before.len()
                )
            })?;
            // A byte order mark, as some editors write, is no part of the program.
            if text.starts_with('\u{feff}') {
                text.drain(..'\u{feff}'.len_utf8());
            }
            Ok(Source { name: path.display().to_string(), text })
        }
    }
}

impl ProgramArgs {
    pub fn read(&self) -> miette::Result<Source> {
        read_source(self.rules.as_deref())
    }
}

impl RulesArgs {
    /// Loads and checks the program; warnings go to stderr.
    pub fn load(&self) -> miette::Result<Program> {
        let source = read_source(self.rules.as_deref())?;
        let checked = check::load(&source.name, &source.text, &self.overrides)?;
        for w in checked.warnings {
            errln!("{:?}", source.report(w));
        }
        Ok(checked.program)
    }
}

impl Source {
    /// A report of `diagnostic` with this source attached.
    pub fn report(&self, diagnostic: impl miette::Diagnostic + Send + Sync + 'static) -> Report {
        Report::new(diagnostic).with_source_code(NamedSource::new(&self.name, self.text.clone()))
    }
}

pub fn parse_override(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((name, value)) if !name.trim().is_empty() => Ok((name.trim().to_string(), value.trim().to_string())),
        _ => Err(format!("expected NAME=VALUE, found `{text}`")),
    }
}

/// An error for a failed `--format json` run, whose details went to stdout.
pub fn failed(name: &str, errors: usize) -> Report {
    miette!("`{name}` has {errors} error{}", if errors == 1 { "" } else { "s" })
}
