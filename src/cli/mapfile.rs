//! Reading and writing categorical maps for the evaluation commands.
//!
//! Uses the stop-gap text reader `gridlore::eval::textmap` until
//! `gridlore::format` lands on main; then these two functions call
//! `format::read_categorical` / `format::write_categorical` instead.

use gridlore::eval::textmap;
use gridlore::map::CategoricalMap;
use miette::{miette, IntoDiagnostic, WrapErr};
use std::path::Path;

pub fn read(path: &Path) -> miette::Result<CategoricalMap> {
    let text = std::fs::read_to_string(path)
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot read `{}`", path.display()))?;
    textmap::parse(&text).map_err(|e| miette!("`{}`: {e}", path.display()))
}

/// Writes `map` to `output`, refusing to overwrite any of `inputs`.
pub fn write(output: &Path, map: &CategoricalMap, inputs: &[&Path]) -> miette::Result<()> {
    if gridlore::output::is_same_file(output, inputs) {
        return Err(miette!(
            help = "choose another output path",
            "`{}` is an input file; refusing to overwrite it",
            output.display()
        ));
    }
    let text = textmap::to_text(map);
    gridlore::output::write_atomically(output, |w| std::io::Write::write_all(w, text.as_bytes()))
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot write `{}`", output.display()))
}
