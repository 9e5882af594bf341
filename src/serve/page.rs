//! The page: hand-written HTML, CSS and JavaScript, embedded (nothing is loaded from the network).

/// The HTML.
pub const INDEX: &str = include_str!("page/index.html");
/// The script: the editor's live diagnostics, uploads, solving, pictures and explanations.
pub const SCRIPT: &str = include_str!("page/app.js");
/// The style sheet.
pub const STYLE: &str = include_str!("page/style.css");
