//! Reading and writing categorical maps for the evaluation commands, in any map format.

use super::outputs::{ensure_not_input, print_warnings};
use gridlore::format;
use gridlore::map::CategoricalMap;
use std::path::Path;

pub fn read(path: &Path) -> miette::Result<CategoricalMap> {
    Ok(format::read_categorical(path)?)
}

/// Writes `map` to `output` (format by extension), refusing to overwrite any of `inputs`.
pub fn write(output: &Path, map: &CategoricalMap, inputs: &[&Path]) -> miette::Result<()> {
    ensure_not_input(output, inputs)?;
    print_warnings(&format::write_categorical(output, map)?);
    Ok(())
}
