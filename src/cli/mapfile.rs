//! Reading and writing categorical maps for the evaluation commands, in any map format.

use super::outputs::{ensure_not_input, print_warnings};
use gridlore::format::{self, Format};
use gridlore::map::{categorize, CategoricalMap, MassMap};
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

/// Writes a mass map to `output`: `.npy` keeps the masses, the categorical
/// formats get the categorical map (largest mass, SEMANTICS §1). Call
/// [`Format::of`] on `output` before long work so a bad extension fails first.
pub fn write_mass(output: &Path, map: &MassMap, inputs: &[&Path]) -> miette::Result<()> {
    ensure_not_input(output, inputs)?;
    if Format::of(output)? == Format::Npy {
        format::write_mass(output, map)?;
    } else {
        print_warnings(&format::write_categorical(output, &categorize(map))?);
    }
    Ok(())
}
