//! Reading and writing maps with their frames for the commands, in any map format.

use super::outputs::{ensure_not_input, print_warnings};
use gridlore::format::{self, AnyMap, Format, FormatError, ReadOptions};
use gridlore::map::evidence::Evidence;
use gridlore::map::{categorize, CategoricalMap, MapFrame, MassMap};
use std::path::Path;
use std::sync::OnceLock;

/// The global options' reading choices, set once before any command runs.
static READ_OPTIONS: OnceLock<ReadOptions> = OnceLock::new();

pub fn set_read_options(options: ReadOptions) {
    // Set once by `main`; a second call (none today) keeps the first.
    let _ = READ_OPTIONS.set(options);
}

/// The global options' reading choices.
pub fn read_options() -> ReadOptions {
    *READ_OPTIONS.get_or_init(ReadOptions::default)
}

/// Every map a command reads is read with the global options (`--ambiguous`).
pub fn read_any(path: &Path) -> Result<AnyMap, FormatError> {
    format::read_map_with(path, READ_OPTIONS.get_or_init(ReadOptions::default))
}

/// A categorical map; a mass map is categorized.
pub fn read(path: &Path) -> miette::Result<CategoricalMap> {
    Ok(read_any(path)?.into_categorical())
}

/// A map as the rules read it: states, and the masses of a mass map ([`format::fused`]).
pub fn read_fused(path: &Path) -> Result<(CategoricalMap, Option<Evidence>), FormatError> {
    Ok(format::fused(read_any(path)?))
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
