//! The `--rules FILE` and `--set NAME=VALUE` options shared by every command
//! that applies rules, and loading the program they name.

use gridlore::check::{self, ir::Program};
use miette::{miette, IntoDiagnostic, WrapErr};
use std::path::PathBuf;

#[derive(clap::Args, Clone, Debug)]
pub struct RulesArgs {
    /// Rule program (`.rules`); the built-in office rules of the paper when absent.
    #[arg(long, value_name = "FILE")]
    pub rules: Option<PathBuf>,
    /// Override a parameter of the program, e.g. `--set wall_len=23` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    pub overrides: Vec<(String, String)>,
}

fn parse_override(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_owned(), v.trim().to_owned())),
        _ => Err(format!("expected NAME=VALUE, found `{text}`")),
    }
}

impl RulesArgs {
    /// The rule source and the name to show in messages.
    pub fn source(&self) -> miette::Result<(String, String)> {
        match &self.rules {
            None => Ok(("office.rules (built in)".to_owned(), gridlore::OFFICE_RULES.to_owned())),
            Some(path) => {
                let text = std::fs::read(path)
                    .into_diagnostic()
                    .wrap_err_with(|| format!("cannot read the rules file `{}`", path.display()))?;
                let text = String::from_utf8(text)
                    .map_err(|e| miette!("`{}` is not UTF-8 text (byte {})", path.display(), e.utf8_error().valid_up_to()))?;
                Ok((path.display().to_string(), text))
            }
        }
    }

    /// Loads and checks the program; warnings go to stderr.
    pub fn load(&self) -> miette::Result<Program> {
        let (name, source) = self.source()?;
        let checked = check::load(&name, &source, &self.overrides)?;
        for w in checked.warnings {
            let report = miette::Report::new(w).with_source_code(miette::NamedSource::new(&name, source.clone()));
            eprintln!("{report:?}");
        }
        Ok(checked.program)
    }
}
