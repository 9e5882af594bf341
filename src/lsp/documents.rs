//! The open documents: the text the editor has (not the file on disk), its
//! version, and its program analysed after every change.

use super::analysis::Analysis;
use super::position::{uri_to_path, Encoding, LineIndex};
use lsp_types::{TextDocumentContentChangeEvent, Uri};
use std::collections::HashMap;

/// One open document.
pub struct Document {
    /// The text as the editor has it.
    pub text: String,
    /// The editor's version of it, echoed in diagnostics.
    pub version: i32,
    /// Its program, analysed.
    pub analysis: Analysis,
}

/// The open documents by URI.
#[derive(Default)]
pub struct Documents {
    open: HashMap<Uri, Document>,
}

/// Analyses a document's text as `gridlore check FILE` would, with includes
/// read from disk relative to its file (from the working directory for a
/// document that is not a file, such as an unsaved one).
fn analyse(uri: &Uri, text: &str) -> Analysis {
    let path = uri_to_path(uri);
    let name = path.as_ref().map_or_else(|| uri.as_str().to_string(), |p| p.display().to_string());
    Analysis::new(&name, text, path)
}

impl Documents {
    /// Opens (or reopens) a document.
    pub fn open(&mut self, uri: Uri, text: String, version: i32) -> &Document {
        let analysis = analyse(&uri, &text);
        self.open.insert(uri.clone(), Document { text, version, analysis });
        &self.open[&uri]
    }

    /// Applies the editor's changes in order: a change without a range replaces the text.
    /// `None` when the document is not open.
    pub fn change(
        &mut self,
        uri: &Uri,
        version: i32,
        changes: Vec<TextDocumentContentChangeEvent>,
        encoding: Encoding,
    ) -> Option<&Document> {
        let doc = self.open.get_mut(uri)?;
        for change in changes {
            match change.range {
                None => doc.text = change.text,
                Some(range) => {
                    let lines = LineIndex::new(&doc.text, encoding);
                    let start = lines.offset(range.start);
                    let end = lines.offset(range.end).max(start);
                    doc.text.replace_range(start..end, &change.text);
                }
            }
        }
        doc.version = version;
        doc.analysis = analyse(uri, &doc.text);
        Some(doc)
    }

    /// Analyses every open document again (a file they include may have been saved).
    pub fn reanalyse_all(&mut self) {
        for (uri, doc) in &mut self.open {
            doc.analysis = analyse(uri, &doc.text);
        }
    }

    /// Forgets a document; whether it was open.
    pub fn close(&mut self, uri: &Uri) -> bool {
        self.open.remove(uri).is_some()
    }

    /// An open document.
    pub fn get(&self, uri: &Uri) -> Option<&Document> {
        self.open.get(uri)
    }

    /// Every open document.
    pub fn iter(&self) -> impl Iterator<Item = (&Uri, &Document)> {
        self.open.iter()
    }
}
