//! Checks and progress shared by the commands that write files.

use gridlore::format::{self, Format, FormatError};
use gridlore::map::MassMap;
use gridlore::output::{check_writable, is_same_file};
use indicatif::{ProgressBar, ProgressStyle};
use miette::Diagnostic;
use std::path::{Path, PathBuf};

/// An output path that cannot be written, found before any work.
#[derive(Debug, thiserror::Error, Diagnostic)]
pub enum OutputProblem {
    /// Writing the output would destroy an input: `solve in.map -o in.map`.
    #[error("refusing to overwrite the input `{}`", path.display())]
    #[diagnostic(code(cli::output_is_input), help("choose another output file with `-o`"))]
    IsInput { path: PathBuf },
    /// The output is a folder, or its folder does not exist: `solve in.map -o nodir/d.map`.
    #[error("cannot write `{}`: {reason}", path.display())]
    #[diagnostic(code(cli::output_unwritable), help("choose an output file in an existing folder with `-o`"))]
    Unwritable { path: PathBuf, reason: String },
}

/// Fails when any file that writing `output` creates is one of the files `inputs` read,
/// or cannot be written at all (checked before any work is done).
pub fn ensure_not_input(output: &Path, inputs: &[&Path]) -> Result<(), OutputProblem> {
    let read: Vec<PathBuf> = inputs.iter().flat_map(|i| format::input_files(i)).collect();
    let read: Vec<&Path> = read.iter().map(PathBuf::as_path).collect();
    for file in format::output_files(output) {
        if is_same_file(&file, &read) {
            return Err(OutputProblem::IsInput { path: file });
        }
        if let Err(e) = check_writable(&file) {
            return Err(OutputProblem::Unwritable { path: file, reason: e.to_string() });
        }
    }
    Ok(())
}

/// A spinner or bar on stderr, drawn only when stderr is a terminal.
pub fn progress(message: String) -> ProgressBar {
    let bar = ProgressBar::new(0).with_message(message);
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} {wide_bar} {pos}/{len} rows")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Reads a mass map (any format), with a progress bar for large `.npy` files.
pub fn read_mass_shown(path: &Path) -> Result<MassMap, FormatError> {
    if Format::of(path)? != Format::Npy {
        return format::read_mass(path);
    }
    let bar = progress(format!("reading {}", path.display()));
    let map = format::npy::read_with_progress(path, &mut |done, total| {
        bar.set_length(total);
        bar.set_position(done);
    });
    bar.finish_and_clear();
    map
}

/// Prints a writer's warnings.
pub fn print_warnings(warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// Writes `text` to standard output. A closed pipe ends the process quietly
/// (as `head` expects); any other failure, such as a full disk, is an error
/// instead of a panic.
pub fn print_stdout(text: &str) -> miette::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(miette::miette!("cannot write to standard output: {e}")),
    }
}
