//! Where a rule program comes from: a rules file (positional for `check` and
//! `show`, `--rules` for the commands that also take a map) or the built-in
//! office rules, plus `--set NAME=VALUE` overrides.

use super::outputs::errln;
use gridlore::check;
use gridlore::ir::Program;
use miette::{miette, NamedSource, Report};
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

/// Reads a rules file (UTF-8, a byte order mark dropped, like every text
/// file gridlore reads), or the built-in program.
fn read_source(path: Option<&Path>) -> miette::Result<Source> {
    match path {
        None => Ok(Source { name: gridlore::OFFICE_RULES_NAME.into(), text: gridlore::OFFICE_RULES.to_string() }),
        Some(path) => Ok(Source { name: path.display().to_string(), text: gridlore::format::read_text(path)? }),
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
