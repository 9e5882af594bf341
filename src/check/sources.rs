//! The files of one rule program laid end to end: every span of the program
//! (parse tree, IR, diagnostics) is an offset into this text, and miette
//! renders each label against the file it falls in, with that file's name,
//! lines and columns. Written by hand because a diagnostic's labels may lie in
//! different files (a name declared twice), and miette's `NamedSource` holds one.

use miette::{MietteError, MietteSpanContents, SourceCode, SourceSpan, SpanContents};
use std::path::PathBuf;

/// The files of a program, in the order they were read.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Sources {
    files: Vec<SourceFile>,
}

/// One file of a program.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceFile {
    /// The name in messages: the path as given, or `office.rules (built in)`.
    pub name: String,
    /// The text.
    pub text: String,
    /// Where the text starts in the program's offsets.
    pub base: usize,
    /// The file on disk, which relative includes start from; `None` for a
    /// built-in program or text given directly (includes then start from the
    /// working directory).
    pub path: Option<PathBuf>,
}

impl Sources {
    /// One file, at offset 0.
    pub fn single(name: &str, text: &str) -> Sources {
        let mut s = Sources::default();
        s.push(name, text, None);
        s
    }

    /// Adds a file after the others and returns its base offset. One byte is
    /// left between files, so that an offset at the end of one file is not the
    /// start of the next.
    pub fn push(&mut self, name: &str, text: &str, path: Option<PathBuf>) -> usize {
        let base = self.files.last().map_or(0, |f| f.base + f.text.len() + 1);
        self.files.push(SourceFile { name: name.to_string(), text: text.to_string(), base, path });
        base
    }

    /// The files, in the order they were read.
    pub fn files(&self) -> &[SourceFile] {
        &self.files
    }

    /// The file an offset falls in (its end included).
    pub fn file_at(&self, offset: usize) -> Option<&SourceFile> {
        self.files.iter().rev().find(|f| f.base <= offset && offset <= f.base + f.text.len())
    }

    /// The file, 1-based line and 1-based column (in characters) of an offset.
    pub fn position(&self, offset: usize) -> Option<(&str, usize, usize)> {
        let file = self.file_at(offset)?;
        let (line, column) = super::report::line_column(&file.text, offset - file.base);
        Some((file.name.as_str(), line, column))
    }
}

impl SourceCode for Sources {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let file = self.file_at(span.offset()).ok_or(MietteError::OutOfBounds)?;
        let local = SourceSpan::new((span.offset() - file.base).into(), span.len());
        let contents = file.text.as_str().read_span(&local, context_lines_before, context_lines_after)?;
        let shown = SourceSpan::new((contents.span().offset() + file.base).into(), contents.span().len());
        Ok(Box::new(MietteSpanContents::new_named(
            file.name.clone(),
            contents.data(),
            shown,
            contents.line(),
            contents.column(),
            contents.line_count(),
        )))
    }
}
