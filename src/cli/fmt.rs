//! `gridlore fmt [--check] FILES...`: rules files in the canonical layout
//! (docs/LANGUAGE.md, "Layout"), rewritten in place, or `-` read from standard
//! input and written to standard output. `--check` writes nothing and prints a
//! unified diff for every file that is not laid out so.

use super::outputs::{errln, out};
use gridlore::check::LoadFailure;
use gridlore::fmt::{format_source, FmtError};
use gridlore::format::output::write_atomically;
use miette::{miette, Report};
use std::io::Write as _;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The `.rules` files, each rewritten in place if its layout changes (`-`: standard input,
    /// formatted to standard output).
    #[arg(required = true, value_name = "FILES")]
    files: Vec<PathBuf>,
    /// Write nothing: print a unified diff for each file not in the canonical layout, and exit 1 if there is one.
    #[arg(long)]
    check: bool,
}

pub fn run(args: Args) -> miette::Result<()> {
    let mut failures = Vec::new();
    let mut unformatted = 0;
    for path in &args.files {
        match one(path, args.check) {
            Ok(changed) => unformatted += usize::from(changed),
            Err(report) => failures.push(report),
        }
    }
    // Each file that cannot be formatted is reported as `check` reports it; the last one is the error.
    if let Some(last) = failures.pop() {
        for report in failures {
            errln!("{report:?}");
        }
        return Err(last);
    }
    if args.check && unformatted > 0 {
        return Err(miette!(
            help = "`gridlore fmt FILES` rewrites them",
            "{unformatted} of {} files not in the canonical layout",
            args.files.len()
        ));
    }
    Ok(())
}

/// Formats one file, or standard input for `-`; returns whether the layout changed.
/// An unchanged file is not written, so its modification time stays.
fn one(path: &Path, check: bool) -> miette::Result<bool> {
    let stdin = path.as_os_str() == "-";
    let (name, text) = if stdin {
        let mut text = std::io::read_to_string(std::io::stdin())
            .map_err(|e| miette!("cannot read the rules from standard input: {e}"))?;
        // As for a file: a byte order mark is not part of the program.
        if text.starts_with('\u{feff}') {
            text.drain(..'\u{feff}'.len_utf8());
        }
        ("<stdin>".to_string(), text)
    } else {
        (path.display().to_string(), gridlore::format::read_text(path)?)
    };
    let formatted = match format_source(&text) {
        Ok(formatted) => formatted,
        Err(FmtError::Syntax(errors)) => return Err(LoadFailure::syntax(&name, &text, errors).into()),
        Err(internal) => return Err(Report::new(internal).wrap_err(format!("cannot format `{name}`"))),
    };
    let changed = formatted != text;
    if check {
        if changed {
            out!("{}", diff(&name, &text, &formatted))?;
        }
    } else if stdin {
        out!("{formatted}")?;
    } else if changed && hard_links(path) > 1 {
        // Replacing the file would cut it from its other names: rewritten in place instead (the formatted text is
        // complete in memory, and a rules file is small).
        write_in_place(path, formatted.as_bytes()).map_err(|e| miette!("cannot write `{name}`: {e}"))?;
    } else if changed {
        write_atomically(path, |w| w.write_all(formatted.as_bytes()))
            .map_err(|e| miette!("cannot write `{name}`: {e}"))?;
    }
    Ok(changed)
}

/// How many names the file has (1 for a file without other hard links; 0 when it cannot be told).
fn hard_links(path: &Path) -> u64 {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).map_or(0, |m| m.nlink())
}

fn write_in_place(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut file = std::fs::OpenOptions::new().write(true).truncate(true).open(path)?;
    file.write_all(bytes)?;
    file.sync_all()
}

/// `old` against `new` as a unified diff, both sides named `name` (so `patch -p0` applies it).
fn diff(name: &str, old: &str, new: &str) -> String {
    similar::TextDiff::from_lines(old, new).unified_diff().context_radius(3).header(name, name).to_string()
}
