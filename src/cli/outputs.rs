//! Checks and progress shared by the commands that write files.

use gridlore::format::output::{check_writable, is_same_file};
use gridlore::format::{self, Format, FormatError};
use gridlore::map::{CategoricalMap, MassMap};
use indicatif::ProgressBar;
use miette::Diagnostic;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// `print!` to standard output that returns an error instead of panicking
/// when the output fails (a full disk, `/dev/full`): use with `?`.
macro_rules! out {
    ($($arg:tt)*) => { $crate::cli::outputs::print_stdout(&format!($($arg)*)) };
}

/// `println!` that returns an error instead of panicking: use with `?`.
macro_rules! outln {
    ($($arg:tt)*) => { $crate::cli::outputs::print_stdout(&format!("{}\n", format_args!($($arg)*))) };
}

/// `eprintln!` that never panics: a message to a standard error that cannot
/// take it (full, closed) is dropped, since there is nowhere left to report it.
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        // Formatted first and written in one call: standard error is unbuffered, and a report written piece by piece
        // takes a system call per piece.
        let _ = std::io::stderr().lock().write_all(format!("{}\n", format_args!($($arg)*)).as_bytes());
    }};
}

pub(crate) use {errln, out, outln};

/// Whether an output file of this command is standard output (see [`ensure_not_input`]).
static STDOUT_IS_OUTPUT: AtomicBool = AtomicBool::new(false);

/// An output path that cannot be written, found before any work.
#[derive(Debug, thiserror::Error, Diagnostic)]
pub enum OutputProblem {
    /// Writing the output would destroy an input: `solve in.map -o in.map`.
    #[error("refusing to overwrite the input `{}`", path.display())]
    #[diagnostic(code(gridlore::cli::output_is_input), help("choose another output file with `-o`"))]
    IsInput { path: PathBuf },
    /// The output is a folder, or its folder does not exist: `solve in.map -o nodir/d.map`.
    #[error("cannot write `{}`: {reason}", path.display())]
    #[diagnostic(
        code(gridlore::cli::output_unwritable),
        help("choose an output file in an existing folder with `-o`")
    )]
    Unwritable { path: PathBuf, reason: String },
    /// Two outputs of one command are the same file: `compile -o o.wcnf --names o.wcnf`.
    #[error("`{}` and `{}` are the same file", first.display(), second.display())]
    #[diagnostic(code(gridlore::cli::outputs_overlap), help("give each output its own file"))]
    Overlap { first: PathBuf, second: PathBuf },
    /// A file prefix that is a folder: `explain --all out/`.
    #[error("`{}` is a folder, not a file prefix", path.display())]
    #[diagnostic(code(gridlore::cli::prefix_is_folder), help("give a prefix inside it, e.g. `{}`", path.join("why").display()))]
    PrefixIsFolder { path: PathBuf },
}

/// [`ensure_not_input`] for every output of one command, and that no two of
/// them (with the files they bring: a ROS image, a `.npy` frame) are one file.
pub fn ensure_outputs(outputs: &[&Path], inputs: &[&Path]) -> Result<(), OutputProblem> {
    let mut seen: Vec<(PathBuf, PathBuf)> = Vec::new();
    for &output in outputs {
        ensure_not_input(output, inputs)?;
        for file in format::output_files(output) {
            let key = identity(&file);
            if let Some((first, _)) = seen.iter().find(|(_, k)| *k == key) {
                return Err(OutputProblem::Overlap { first: first.clone(), second: file });
            }
            seen.push((file, key));
        }
    }
    Ok(())
}

/// What a path names, also when the file does not exist yet: its folder made
/// canonical, then its name (`-` and devices are their own names).
fn identity(path: &Path) -> PathBuf {
    if let Ok(canonical) = std::fs::canonicalize(path) {
        return canonical;
    }
    let folder = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let folder = std::fs::canonicalize(folder).unwrap_or_else(|_| folder.to_owned());
    path.file_name().map_or(folder.clone(), |name| folder.join(name))
}

/// The files `PREFIX.a`, `PREFIX.b`, … of an output prefix; an error when the prefix is a folder.
pub fn prefixed(prefix: &Path, extensions: &[&str]) -> Result<Vec<PathBuf>, OutputProblem> {
    let text = prefix.as_os_str().to_string_lossy();
    if prefix.is_dir() || text.ends_with('/') {
        return Err(OutputProblem::PrefixIsFolder { path: prefix.to_owned() });
    }
    Ok(extensions.iter().map(|e| prefix.with_extension(e)).collect())
}

/// Fails when any file that writing `output` creates is one of the files `inputs` read,
/// or cannot be written at all (checked before any work is done).
/// Marks standard output as taken by an output file (`-o -`, `-o map:-`): from then on
/// [`print_stdout`] sends the command's report to standard error, so the stream stays clean.
pub fn ensure_not_input(output: &Path, inputs: &[&Path]) -> Result<(), OutputProblem> {
    let read: Vec<PathBuf> = inputs.iter().flat_map(|i| format::input_files(i)).collect();
    let read: Vec<&Path> = read.iter().map(PathBuf::as_path).collect();
    for file in format::output_files(output) {
        if file.as_os_str() == "-" {
            STDOUT_IS_OUTPUT.store(true, Ordering::Relaxed);
        }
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
    super::progress::bar(0, "{spinner} {msg} {wide_bar} {pos}/{len} rows").with_message(message)
}

/// Reads a mass map (any format), with a progress bar for large `.npy` files.
pub fn read_mass_shown(path: &Path) -> Result<MassMap, FormatError> {
    if Format::of(path)? != Format::Npy {
        return super::mapfile::read_any(path).map(format::AnyMap::into_mass);
    }
    let bar = progress(format!("reading {}", path.display()));
    let map = format::npy::read_with_progress(path, &mut |done, total| {
        bar.set_length(total);
        bar.set_position(done);
    });
    bar.finish_and_clear();
    map
}

/// Reads a categorical map (any format), with a progress bar for large `.npy` files,
/// whose masses are categorized as they are read (1 byte a cell, not 32).
pub fn read_categorical_shown(path: &Path) -> Result<CategoricalMap, FormatError> {
    if Format::of(path)? != Format::Npy {
        return super::mapfile::read_any(path).map(format::AnyMap::into_categorical);
    }
    let bar = progress(format!("reading {}", path.display()));
    let map = format::npy::read_categorical_with_progress(path, &mut |done, total| {
        bar.set_length(total);
        bar.set_position(done);
    });
    bar.finish_and_clear();
    map
}

/// Prints a writer's warnings.
pub fn print_warnings(warnings: &[String]) {
    for w in warnings {
        errln!("warning: {w}");
    }
}

/// Writes `text` to standard output. A closed pipe ends the process quietly
/// (as `head` expects); any other failure, such as a full disk, is an error
/// instead of a panic.
///
/// Once an output file goes to standard output ([`ensure_not_input`]), the text goes to standard error.
pub fn print_stdout(text: &str) -> miette::Result<()> {
    use std::io::Write;
    if STDOUT_IS_OUTPUT.load(Ordering::Relaxed) {
        errln!("{}", text.strip_suffix('\n').unwrap_or(text));
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(miette::miette!("cannot write to standard output: {e}")),
    }
}
