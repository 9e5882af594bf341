//! Reading and writing maps with their frames for the commands, in any map format.

use super::outputs::{ensure_not_input, print_warnings};
use gridlore::format::{self, Format};
use gridlore::map::{categorize, CategoricalMap, MapFrame, MassMap};
use std::path::Path;

pub fn read(path: &Path) -> miette::Result<CategoricalMap> {
    Ok(format::read_categorical(path)?)
}

/// A categorical map and its frame, if its format keeps one.
pub fn read_with_frame(path: &Path) -> miette::Result<(CategoricalMap, Option<MapFrame>)> {
    let map = format::read_categorical(path)?;
    let frame = format::read_frame(path, map.width(), map.height())?;
    Ok((map, frame))
}

/// Writes `map` (and its frame) to `output` (format by extension), refusing to overwrite any of `inputs`.
pub fn write(output: &Path, map: &CategoricalMap, frame: Option<&MapFrame>, inputs: &[&Path]) -> miette::Result<()> {
    ensure_not_input(output, inputs)?;
    print_warnings(&format::write_categorical(output, map, frame)?);
    Ok(())
}

/// Writes a mass map to `output`: `.npy` keeps the masses, the categorical
/// formats get the categorical map (largest mass, SEMANTICS §1). Call
/// [`Format::of`] on `output` before long work so a bad extension fails first.
pub fn write_mass(output: &Path, map: &MassMap, frame: Option<&MapFrame>, inputs: &[&Path]) -> miette::Result<()> {
    ensure_not_input(output, inputs)?;
    if Format::of(output)? == Format::Npy {
        format::write_mass(output, map, frame)?;
    } else {
        print_warnings(&format::write_categorical(output, &categorize(map), frame)?);
    }
    Ok(())
}
