//! The MaxSAT method (BK) of the benchmark tables: the built-in office rules with
//! `--set` overrides, solved to the proven optimum.

use crate::cli::outputs::errln;
use gridlore::check;
use gridlore::eval::{Measurement, Method, MethodError, Rules};
use gridlore::map::CategoricalMap;
use std::process::{Command, Stdio};

/// BK under the label `label`, the office rules with `overrides` applied
/// (a later override of the same name wins).
pub fn bk(label: &str, overrides: &[(String, String)]) -> miette::Result<Box<dyn Method>> {
    let checked = check::load("office.rules (built in)", gridlore::OFFICE_RULES, overrides)?;
    for w in &checked.warnings {
        errln!("warning: {w}");
    }
    Ok(Box::new(Rules::new(label, checked.program)))
}

/// A method run by `gridlore bench derive-run` in a child process per map:
/// the baseline (`overrides` = `None`) or the office rules with `overrides`.
/// The child's own time and peak memory are what the tables report.
pub fn isolated(label: &str, overrides: Option<&[(String, String)]>) -> miette::Result<Box<dyn Method>> {
    if let Some(overrides) = overrides {
        // Errors in the overrides show here, once, with their diagnostics.
        bk(label, overrides)?;
    }
    Ok(Box::new(Isolated { label: label.to_owned(), overrides: overrides.map(<[_]>::to_vec) }))
}

struct Isolated {
    label: String,
    overrides: Option<Vec<(String, String)>>,
}

impl Isolated {
    fn child(&self, input: &CategoricalMap) -> Result<(CategoricalMap, Measurement), MethodError> {
        let dir = gridlore::format::output::ScratchDir::new_in(&std::env::temp_dir(), ".gridlore-bench")?;
        let (input_path, output_path) = (dir.path().join("input.map"), dir.path().join("derived.map"));
        gridlore::format::write_categorical(&input_path, input, None)?;
        let mut cmd = Command::new(std::env::current_exe()?);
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
        Ok((gridlore::format::read_categorical(&output_path)?, measured))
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
