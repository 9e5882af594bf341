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
        return Ok(vec![check::Root::text(gridlore::OFFICE_RULES_NAME, gridlore::OFFICE_RULES)]);
    }
    paths
        .iter()
        .map(|p| {
            if p.as_os_str() == "-" {
                // Standard input (an editor piping its buffer); includes start from the working directory.
                let text = std::io::read_to_string(std::io::stdin())
                    .map_err(|e| miette!("cannot read the rules from standard input: {e}"))?;
                return Ok(check::Root::text("<stdin>", text));
            }
            Ok(check::Root {
                path: Some(p.clone()),
                ..check::Root::text(p.display().to_string(), gridlore::format::read_text(p)?)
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
    // A warning repeated word for word (one per conjunct of a long rule) is shown once, with its count: each would
    // print the same source line again.
    let mut shown: Vec<(String, usize)> = Vec::new();
    for w in &checked.warnings {
        let text = w.to_string();
        match shown.iter_mut().find(|(t, _)| *t == text) {
            Some((_, n)) => *n += 1,
            None => {
                errln!("{:?}", Report::new(w.clone()).with_source_code(checked.sources.clone()));
                shown.push((text, 1));
            }
        }
    }
    for (text, n) in shown.into_iter().filter(|(_, n)| *n > 1) {
        errln!("  ⚠ {n} times in all, the first shown above (`check --format json` lists each): {text}");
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
