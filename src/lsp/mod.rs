//! `gridlore lsp`: a Language Server for `.rules` files, over standard input
//! and output, built on the checker's spans.
//!
//! It keeps the text of every open document, checks it after each change as
//! `gridlore check` checks a file (includes read from disk, relative to the
//! document's file) and publishes the same diagnostics (codes, messages, help).
//! It answers hover (a parameter's type, value and range, a state set's
//! states, a pattern's cells or a family's windows, a rule's weight), go to
//! definition and find references (parameters, stencils, stencil groups,
//! variables, included files), completion (names in scope, states, shapes,
//! keywords of the grammar), formatting ([`crate::fmt::format_source`]) and
//! document symbols. Columns are UTF-8 bytes when the client offers them,
//! UTF-16 code units otherwise.
//!
//! ```
//! // initialize, then exit without shutdown: served, but not a clean exit.
//! let frame = |body: &str| format!("Content-Length: {}\r\n\r\n{body}", body.len());
//! let input = frame(r#"{"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}}"#)
//!     + &frame(r#"{"jsonrpc":"2.0","method":"exit"}"#);
//! let mut output = Vec::new();
//! let clean = gridlore::lsp::serve(input.as_bytes(), &mut output)?;
//! assert!(!clean);
//! assert!(String::from_utf8_lossy(&output).contains(r#""hoverProvider":true"#));
//! # Ok::<(), std::io::Error>(())
//! ```

mod analysis;
mod complete;
mod diagnostics;
mod documents;
mod hover;
mod navigate;
mod position;
mod server;
mod transport;

pub use server::serve;

/// Serves a client over standard input and output (what `gridlore lsp` runs).
/// Returns whether the client shut the server down before `exit`.
///
/// # Errors
/// When standard input cannot be read or standard output written.
pub fn serve_stdio() -> std::io::Result<bool> {
    serve(std::io::stdin().lock(), std::io::stdout().lock())
}
