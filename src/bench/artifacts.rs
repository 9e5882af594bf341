//! Writing a benchmark's files: each written atomically, every failure naming its file.

use crate::format::output::write_atomically;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Writing one output file failed.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("cannot write `{}`", path.display())]
#[diagnostic(code(gridlore::bench::write))]
pub struct ArtifactError {
    /// The file that could not be written.
    pub path: PathBuf,
    /// The I/O error; a JSON or PNG encoding failure is wrapped in one.
    #[source]
    pub source: io::Error,
}

/// Writes `bytes` to `path` and returns the path.
///
/// # Errors
/// The file cannot be written.
pub fn write(path: &Path, bytes: &[u8]) -> Result<PathBuf, ArtifactError> {
    write_atomically(path, |w| w.write_all(bytes)).map_err(|source| ArtifactError { path: path.to_owned(), source })?;
    Ok(path.to_owned())
}

/// Writes `value` as pretty JSON with a final newline.
///
/// # Errors
/// The file cannot be written.
pub fn json(path: &Path, value: &impl serde::Serialize) -> Result<PathBuf, ArtifactError> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| ArtifactError { path: path.to_owned(), source: io::Error::other(e) })?;
    write(path, format!("{text}\n").as_bytes())
}

/// Writes a picture as PNG.
///
/// # Errors
/// The picture cannot be encoded or the file written.
pub fn png(path: &Path, img: &image::RgbImage) -> Result<PathBuf, ArtifactError> {
    let mut bytes = Vec::new();
    img.write_to(&mut io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| ArtifactError { path: path.to_owned(), source: io::Error::other(e) })?;
    write(path, &bytes)
}

/// Creates a folder and its parents.
///
/// # Errors
/// The folder cannot be created.
pub fn create_dir(path: &Path) -> Result<(), ArtifactError> {
    std::fs::create_dir_all(path).map_err(|source| ArtifactError { path: path.to_owned(), source })
}
