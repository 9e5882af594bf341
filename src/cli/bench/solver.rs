//! The MaxSAT method (BK) of the benchmark tables: the built-in office rules with
//! `--set` overrides, solved to the proven optimum.

use gridlore::check;
use gridlore::eval::{FnMethod, Method, MethodError};
use gridlore::map::CategoricalMap;
use gridlore::pipeline::{derive, DeriveOptions};

/// BK under the label `label`, the office rules with `overrides` applied
/// (a later override of the same name wins).
pub fn bk(label: &str, overrides: &[(String, String)]) -> miette::Result<Box<dyn Method>> {
    let checked = check::load("office.rules (built in)", gridlore::OFFICE_RULES, overrides)?;
    for w in &checked.warnings {
        eprintln!("warning: {w}");
    }
    let program = checked.program;
    let options = DeriveOptions::default();
    Ok(Box::new(FnMethod::new(label, move |y: &CategoricalMap| -> Result<CategoricalMap, MethodError> {
        let d = derive(&program, y, &options)?;
        if !d.optimal {
            return Err("the solver stopped before proving the optimum".into());
        }
        Ok(d.derived)
    })))
}
