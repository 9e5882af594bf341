//! `include` and `override param`: a program read from several files.
//!
//! The loader reads the root files in order and replaces every `include` by
//! the declarations of the included file, recursively; a file (or built-in
//! program) already read is not read again, so diamonds and cycles end. All
//! files share one offset space ([`Sources`]), so the checker sees one list
//! of declarations and reports a clash of names with both places.

use super::error::CheckError;
use super::sources::Sources;
use crate::ast::{File, IncludeTarget, Item};
use crate::diag::suggest;
use crate::parse::{self, ParseError};
use std::path::{Path, PathBuf};

/// The programs `include NAME` names, with their text.
pub const BUILTIN: [(&str, &str); 4] = [
    ("office", crate::OFFICE_RULES),
    ("furniture", include_str!("../../rules/furniture.rules")),
    ("roads", include_str!("../../rules/roads.rules")),
    ("baseline", include_str!("../../rules/baseline.rules")),
];

/// The largest file an `include "PATH"` reads: a rules program is a few kilobytes, and the limit keeps
/// `include "/dev/zero"`-like mistakes (or a 2 GB log named by accident) from filling the memory.
pub const MAX_INCLUDE_BYTES: u64 = 1 << 20;

/// How deep includes may nest (a file including a file including ...): deeper chains are an error of their own.
pub const MAX_INCLUDE_DEPTH: usize = 64;

/// What `include "PATH"` may read, for a root file and everything it includes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Includes {
    /// Regular files of at most [`MAX_INCLUDE_BYTES`], a relative path from the including file's folder (the command
    /// line, the editor).
    #[default]
    Files,
    /// The shipped programs by name only (`include office`); the file system is never looked at, not even to tell
    /// whether a path exists (the playground, whose programs come from web pages).
    Builtin,
}

/// One file the program starts from.
#[derive(Clone, Debug)]
pub struct Root {
    /// Its name in messages.
    pub name: String,
    /// Its text.
    pub text: String,
    /// Where it is on disk (relative includes start from its folder), if anywhere.
    pub path: Option<PathBuf>,
    /// What its includes may read.
    pub includes: Includes,
}

impl Root {
    /// A root file that is not on disk (relative includes start from the working folder), including files.
    pub fn text(name: impl Into<String>, text: impl Into<String>) -> Root {
        Root { name: name.into(), text: text.into(), path: None, includes: Includes::Files }
    }
}

/// What reading the files gave: the declarations, the files, and the
/// problems found on the way (syntax errors, unreadable includes).
pub(super) struct Loaded {
    pub file: File,
    pub sources: Sources,
    pub parse_errors: Vec<ParseError>,
    pub include_errors: Vec<CheckError>,
}

/// Reads `roots` and everything they include.
pub(super) fn read(roots: &[Root]) -> Loaded {
    let mut loader = Loader {
        sources: Sources::default(),
        seen: Vec::new(),
        items: Vec::new(),
        parse_errors: Vec::new(),
        include_errors: Vec::new(),
        depth: 0,
    };
    for root in roots {
        if let Some(p) = &root.path {
            loader.seen.push(Seen::File(canonical(p)));
        }
        loader.file(&root.name, &root.text, root.path.clone(), root.includes);
    }
    Loaded {
        file: File { items: loader.items },
        sources: loader.sources,
        parse_errors: loader.parse_errors,
        include_errors: loader.include_errors,
    }
}

#[derive(PartialEq, Eq)]
enum Seen {
    File(PathBuf),
    Builtin(&'static str),
}

struct Loader {
    sources: Sources,
    seen: Vec<Seen>,
    items: Vec<Item>,
    parse_errors: Vec<ParseError>,
    include_errors: Vec<CheckError>,
    /// How many includes lead to the file being read.
    depth: usize,
}

impl Loader {
    fn file(&mut self, name: &str, text: &str, path: Option<PathBuf>, includes: Includes) {
        let dir = path.as_deref().and_then(Path::parent).map(Path::to_path_buf).unwrap_or_default();
        let base = self.sources.push(name, text, path);
        let file = match parse::parse_at(text, base) {
            Ok(file) => file,
            Err(_) => {
                self.parse_errors.extend(parse::syntax_errors(text, base));
                return;
            }
        };
        for item in file.items {
            match item {
                Item::Include(include) => self.include(&include.target, &dir, includes),
                other => self.items.push(other),
            }
        }
    }

    fn include(&mut self, target: &IncludeTarget, dir: &Path, includes: Includes) {
        match target {
            IncludeTarget::Builtin(name) => {
                let Some((key, text)) = BUILTIN.iter().find(|(n, _)| *n == name.node) else {
                    let names = BUILTIN.map(|(n, _)| n);
                    let help = match suggest::closest(&name.node, names) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None => format!(
                            "the built-in programs are {}; include a file with `include \"PATH\"`",
                            super::params::quoted_list(&names)
                        ),
                    };
                    self.include_errors.push(CheckError::UnknownName {
                        kind: "built-in program",
                        name: name.node.clone(),
                        span: name.span.into(),
                        help: Some(help),
                    });
                    return;
                };
                if self.seen.contains(&Seen::Builtin(key)) {
                    return;
                }
                self.seen.push(Seen::Builtin(key));
                self.file(&format!("{key}.rules (built in)"), text, None, includes);
            }
            IncludeTarget::Path(path) if includes == Includes::Builtin => {
                self.include_errors.push(CheckError::IncludeNotAllowed {
                    path: path.node.clone(),
                    span: path.span.into(),
                    help: format!(
                        "here a program includes the shipped programs by name only (`include office`): {}; paste the \
                         file's rules into the program instead",
                        super::params::quoted_list(&BUILTIN.map(|(n, _)| n))
                    ),
                });
            }
            IncludeTarget::Path(path) if self.depth >= MAX_INCLUDE_DEPTH => {
                self.include_errors.push(CheckError::IncludesTooDeep {
                    path: path.node.clone(),
                    limit: MAX_INCLUDE_DEPTH,
                    span: path.span.into(),
                });
            }
            IncludeTarget::Path(path) => {
                let resolved = dir.join(&path.node);
                let key = Seen::File(canonical(&resolved));
                if self.seen.contains(&key) {
                    return;
                }
                match crate::format::read_regular_text(&resolved, MAX_INCLUDE_BYTES) {
                    Ok(text) => {
                        self.seen.push(key);
                        self.depth += 1;
                        self.file(&resolved.display().to_string(), &text, Some(resolved), includes);
                        self.depth -= 1;
                    }
                    Err(e) => self.include_errors.push(CheckError::IncludeFailed {
                        path: path.node.clone(),
                        reason: e.to_string(),
                        span: path.span.into(),
                        resolved: resolved.display().to_string(),
                        help: "a relative path starts from the folder of the file that includes it; the built-in \
                               programs are included by name: `include office`"
                            .into(),
                    }),
                }
            }
        }
    }
}

/// The path with `.` and `..` resolved where the file exists, so that one file reached two ways is read once.
fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}
