//! A method run in a child process of the `gridlore` binary, one process per
//! map, so that its time and peak memory are its own and no allocator keeps
//! memory from an earlier configuration.
//!
//! The protocol, both sides here: the parent writes the input map into a
//! scratch folder and runs `gridlore bench derive-run --input I --output O`
//! with `--baseline` or the rules' `--set K=V` overrides; the child
//! ([`derive_in_child`]) derives, writes the derived map to O and prints its
//! [`Measurement`] as one JSON line.

use super::method::{measure, Baseline, Measurement, Method, MethodError, Rules};
use crate::check::{CheckWarning, LoadFailure};
use crate::format::output::ScratchDir;
use crate::format::FormatError;
use crate::map::CategoricalMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The baseline or the office rules with overrides, derived in a child process.
pub struct Isolated {
    label: String,
    /// `None`: the baseline.
    overrides: Option<Vec<(String, String)>>,
    exe: PathBuf,
}

impl Isolated {
    /// The baseline, run by the `gridlore` binary `exe`.
    pub fn baseline(label: impl Into<String>, exe: PathBuf) -> Isolated {
        Isolated { label: label.into(), overrides: None, exe }
    }

    /// The office rules with `overrides`, run by the `gridlore` binary `exe`,
    /// and the checker's warnings (checked here, so that a bad override is
    /// reported once with its diagnostics instead of by every child).
    ///
    /// # Errors
    /// The overrides do not check.
    pub fn rules(
        label: impl Into<String>,
        overrides: &[(String, String)],
        exe: PathBuf,
    ) -> Result<(Isolated, Vec<CheckWarning>), LoadFailure> {
        let label = label.into();
        let (_, warnings) = Rules::office(label.as_str(), overrides)?;
        Ok((Isolated { label, overrides: Some(overrides.to_vec()), exe }, warnings))
    }

    fn child(&self, input: &CategoricalMap) -> Result<(CategoricalMap, Measurement), MethodError> {
        let dir = ScratchDir::new_in(&std::env::temp_dir(), ".gridlore-bench")?;
        let (input_path, output_path) = (dir.path().join("input.map"), dir.path().join("derived.map"));
        crate::format::write_categorical(&input_path, input, None)?;
        let mut cmd = Command::new(&self.exe);
        cmd.args(["bench", "derive-run", "--input"]).arg(&input_path).arg("--output").arg(&output_path);
        match &self.overrides {
            None => {
                cmd.arg("--baseline");
            }
            Some(overrides) => {
                for (k, v) in overrides {
                    cmd.arg("--set").arg(format!("{k}={v}"));
                }
            }
        }
        let out = cmd.stdin(Stdio::null()).output()?;
        if !out.status.success() {
            let stderr = String::from_utf8_lossy(&out.stderr);
            return Err(format!("the child process failed ({}): {}", out.status, stderr.trim()).into());
        }
        let measured: Measurement = serde_json::from_slice(&out.stdout)?;
        Ok((crate::format::read_categorical(&output_path)?, measured))
    }
}

impl Method for Isolated {
    fn name(&self) -> &str {
        &self.label
    }

    fn derive(&self, input: &CategoricalMap) -> Result<CategoricalMap, MethodError> {
        self.child(input).map(|(d, _)| d)
    }

    fn derive_self_measured(
        &self,
        input: &CategoricalMap,
    ) -> Result<(CategoricalMap, Option<Measurement>), MethodError> {
        self.child(input).map(|(d, m)| (d, Some(m)))
    }
}

/// The child's side failed.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum ChildError {
    /// The overrides do not check: `--set wall_len=x`.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Rules(Box<LoadFailure>),
    /// The input map does not read, or the derived map cannot be written.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Format(#[from] FormatError),
    /// The derivation failed (a hard rule the map contradicts, a solver that stopped early).
    #[error("the derivation failed")]
    #[diagnostic(code(gridlore::bench::derive_run))]
    Method(#[source] MethodError),
}

/// The child's side: derives the map at `input` with the baseline (`overrides`
/// `None`) or the office rules, writes the derived map to `output` and
/// returns the JSON line to print.
///
/// # Errors
/// The map does not read, the overrides do not check, the derivation fails or
/// the derived map cannot be written.
pub fn derive_in_child(
    input: &Path,
    output: &Path,
    overrides: Option<&[(String, String)]>,
) -> Result<String, ChildError> {
    let map = crate::format::read_categorical(input)?;
    let method: Box<dyn Method> = match overrides {
        None => Box::new(Baseline),
        Some(overrides) => Box::new(Rules::office("BK", overrides).map_err(|e| ChildError::Rules(Box::new(e)))?.0),
    };
    let (derived, measured) = measure(method.as_ref(), &map).map_err(ChildError::Method)?;
    crate::format::write_categorical(output, &derived, None)?;
    // A Measurement is numbers and a flag: serialising it cannot fail.
    Ok(serde_json::to_string(&measured).unwrap_or_default())
}
