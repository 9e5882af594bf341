//! Where a rule program comes from: a rules file (positional for `check` and
//! `show`, `--rules` for the commands that also take a map) or the built-in
//! office rules, plus `--set NAME=VALUE` overrides.

use super::outputs::errln;
use gridlore::check;
use gridlore::ir::Program;
use miette::{miette, Report};
use std::path::{Path, PathBuf};

/// For `check` and `show`: the rules files as positional arguments.
#[derive(clap::Args, Debug)]
pub struct ProgramArgs {
    /// The `.rules` files, read in order as one program (`-`: standard input);
    /// without any, the built-in office rules (`gridlore rules` prints them).
    pub rules: Vec<PathBuf>,
    /// Override a parameter, e.g. `--set wall_len=7` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    pub overrides: Vec<(String, String)>,
}

/// For commands that take a map: `--rules FILE`, repeatable.
#[derive(clap::Args, Clone, Debug)]
pub struct RulesArgs {
    /// Rule program (`.rules`); repeat it to read several files as one program
    /// (`--rules rules/office.rules --rules my.rules`); the built-in office
    /// rules of the paper when absent.
    #[arg(long, value_name = "FILE")]
    pub rules: Vec<PathBuf>,
    /// Override a parameter of the program, e.g. `--set wall_len=23` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    pub overrides: Vec<(String, String)>,
}

/// The root files of a program: each rules file (UTF-8, a byte order mark
/// dropped, like every text file gridlore reads), or the built-in program.
pub fn roots(paths: &[PathBuf]) -> miette::Result<Vec<check::Root>> {
    if paths.is_empty() {
        return Ok(vec![check::Root {
            name: gridlore::OFFICE_RULES_NAME.into(),
            text: gridlore::OFFICE_RULES.to_string(),
            path: None,
        }]);
    }
    paths
        .iter()
        .map(|p| {
            if p.as_os_str() == "-" {
                // Standard input (an editor piping its buffer); includes start from the working directory.
                let text = std::io::read_to_string(std::io::stdin())
                    .map_err(|e| miette!("cannot read the rules from standard input: {e}"))?;
                return Ok(check::Root { name: "<stdin>".into(), text, path: None });
            }
            Ok(check::Root {
                name: p.display().to_string(),
                text: gridlore::format::read_text(p)?,
                path: Some(p.clone()),
            })
        })
        .collect()
}

/// The names of the root files joined, for one-line summaries.
pub fn names(roots: &[check::Root]) -> String {
    roots.iter().map(|r| r.name.as_str()).collect::<Vec<_>>().join(" + ")
}

impl ProgramArgs {
    pub fn roots(&self) -> miette::Result<Vec<check::Root>> {
        roots(&self.rules)
    }
}

impl RulesArgs {
    /// Loads and checks the program; warnings go to stderr.
    pub fn load(&self) -> miette::Result<Program> {
        let checked = check::load_roots(&roots(&self.rules)?, &self.overrides)?;
        warn(&checked);
        Ok(checked.program)
    }

    /// The rules files given, which outputs must not overwrite.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.rules.iter().map(PathBuf::as_path)
    }
}

/// Prints the warnings of a checked program to stderr, with their files.
pub fn warn(checked: &check::Checked) {
    for w in checked.warnings.iter().cloned() {
        errln!("{:?}", Report::new(w).with_source_code(checked.sources.clone()));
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
