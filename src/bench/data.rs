//! Finding the repository's data (`data/`) when no path is given.

use std::path::{Path, PathBuf};

/// None of the places a default data file is looked for holds it.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("cannot find the default {what} `{relative}`; looked in {}", tried.iter().map(|p| format!("`{}`", p.display())).collect::<Vec<_>>().join(" and "))]
#[diagnostic(
    code(gridlore::bench::no_data),
    help("pass the file with `{flag}`, or run from the repository root, which holds `data/`")
)]
pub struct NoData {
    what: &'static str,
    relative: &'static str,
    flag: &'static str,
    tried: Vec<PathBuf>,
}

/// `given` when present; otherwise `data/<relative>` from the current folder,
/// then in this repository's checkout.
///
/// # Errors
/// [`NoData`] when no path is `given` and `data/<relative>` is a file neither under the current folder nor in this
/// repository's checkout; the error lists both paths tried.
pub fn resolve(
    given: Option<PathBuf>,
    relative: &'static str,
    what: &'static str,
    flag: &'static str,
) -> Result<PathBuf, NoData> {
    if let Some(path) = given {
        return Ok(path);
    }
    let tried =
        vec![Path::new("data").join(relative), Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(relative)];
    match tried.iter().find(|p| p.is_file()) {
        Some(found) => Ok(found.clone()),
        None => Err(NoData { what, relative, flag, tried }),
    }
}
