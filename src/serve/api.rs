//! The engine's side of each request, without HTTP: read a map, check a
//! program, solve, explain a cell. Each returns its answer as JSON or an
//! [`ApiError`] with the message the page shows.

use super::store::{LoadedMap, Solved};
use crate::check::report::{self, Report};
use crate::check::{Includes, Root};
use crate::derive::{self, DeriveOptions};
use crate::explain::strength::DEFAULT_MASS_SCALE;
use crate::explain::{explain_cell, text::cell_text};
use crate::format::{self, AnyMap, Format, ReadOptions};
use crate::map::Cell;
use crate::render::{categorical_image, mass_image};
use crate::solve::SolveOptions;
use serde_json::{json, Value};
use std::path::Path;
use std::sync::Arc;

/// The name the page's program carries in diagnostics.
pub const RULES_NAME: &str = "playground.rules";

/// A request that failed: what the page shows, and the HTTP status.
#[derive(Debug)]
pub struct ApiError {
    /// 400 for bad input, 404 for something not (or no longer) kept, 413 for too large, 500 for a failure of the
    /// engine.
    pub status: u16,
    /// The message.
    pub message: String,
    /// A suggestion under it.
    pub help: Option<String>,
    /// A program's diagnostics, when they are why.
    pub diagnostics: Option<Report>,
}

impl ApiError {
    /// An error with `status` and `message`.
    pub fn new(status: u16, message: impl Into<String>) -> ApiError {
        ApiError { status, message: message.into(), help: None, diagnostics: None }
    }

    /// Bad input (400).
    pub fn bad(message: impl Into<String>) -> ApiError {
        ApiError::new(400, message)
    }

    /// Something not found or no longer kept (404).
    pub fn gone(message: impl Into<String>) -> ApiError {
        ApiError::new(404, message)
    }

    /// The error of a diagnostic: its message, and its help.
    pub fn of(status: u16, d: &dyn miette::Diagnostic) -> ApiError {
        ApiError { status, message: d.to_string(), help: d.help().map(|h| h.to_string()), diagnostics: None }
    }

    /// The JSON body: `{"error": MESSAGE, "help": ..., "diagnostics": ...}`.
    pub fn to_json(&self) -> Value {
        json!({ "error": self.message, "help": self.help, "diagnostics": self.diagnostics })
    }
}

/// The last part of an uploaded file's name, keeping letters, digits, `.`, `-` and `_` (no folders, nothing hidden).
fn safe_name(name: &str) -> String {
    let base = name.rsplit(['/', '\\']).next().unwrap_or_default();
    let kept: String = base.chars().filter(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_')).collect();
    let kept = kept.trim_start_matches('.').to_string();
    if kept.is_empty() {
        "upload".into()
    } else {
        kept
    }
}

/// Reads a map file's `bytes`, its format told by `name`'s extension, as a map of at most `max_cells` cells.
///
/// # Errors
/// An unknown extension, a file its format's reader refuses (the message names the file, not where it was kept), or a
/// map above `max_cells` (413).
pub fn read_map(name: &str, bytes: &[u8], read: &ReadOptions, max_cells: u64) -> Result<LoadedMap, ApiError> {
    let name = safe_name(name);
    if Format::of(Path::new(&name)).map_err(|e| ApiError::of(400, &e))? == Format::Ros {
        return Err(ApiError {
            help: Some(format!(
                "start the playground on it, `gridlore serve {name}`, or upload it as a picture: \
                 `gridlore convert {name} -o map.png`"
            )),
            ..ApiError::bad(format!("`{name}` is a ROS map, a YAML file and an image: one upload cannot hold both"))
        });
    }
    let folder = tempfile::tempdir().map_err(|e| ApiError::new(500, format!("cannot keep the upload: {e}")))?;
    let path = folder.path().join(&name);
    std::fs::write(&path, bytes).map_err(|e| ApiError::new(500, format!("cannot keep the upload: {e}")))?;
    // The picture's header is checked against the limit before it is decoded.
    let read = ReadOptions { max_cells: Some(max_cells), ..*read };
    let any = format::read_map_with(&path, &read).map_err(|e| {
        // Messages name the file as uploaded, not the scratch folder it was read from.
        let mut error = match e {
            format::FormatError::TooManyCells { .. } => ApiError {
                help: Some("the limit is `gridlore serve --max-cells`".into()),
                ..ApiError::new(413, e.to_string())
            },
            _ => ApiError::of(400, &e),
        };
        let prefix = format!("{}{}", folder.path().display(), std::path::MAIN_SEPARATOR);
        error.message = error.message.replace(&prefix, "");
        error.help = error.help.map(|h| h.replace(&prefix, ""));
        error
    })?;
    if let Some(message) = above_limit(&name, &any, max_cells) {
        return Err(ApiError {
            help: Some("the limit is `gridlore serve --max-cells`".into()),
            ..ApiError::new(413, message)
        });
    }
    loaded(name.clone(), name, any)
}

/// Why `map`, called `name`, is refused: more cells than `max_cells`; `None` when it is within the limit.
pub fn above_limit(name: &str, map: &AnyMap, max_cells: u64) -> Option<String> {
    let cells = u64::from(map.width()) * u64::from(map.height());
    (cells > max_cells).then(|| {
        format!(
            "`{name}` is {} × {} = {cells} cells, more than the playground's limit of {max_cells} cells",
            map.width(),
            map.height()
        )
    })
}

/// A map as the page shows it: its fused states and masses, and its picture at one pixel per cell.
///
/// # Errors
/// The picture cannot be encoded (500).
pub fn loaded(id: String, name: String, any: AnyMap) -> Result<LoadedMap, ApiError> {
    let picture = match &any {
        AnyMap::Categorical(m) => categorical_image(m, 1),
        AnyMap::Mass(m) => mass_image(m, 1),
    };
    let picture = png(&picture)?;
    let (map, evidence) = format::fused(any);
    Ok(LoadedMap { id, name, map, evidence: evidence.map(Arc::new), picture, rules: None })
}

/// The bytes of a PNG of `img`, as `gridlore render` and `solve -o X.png` encode it.
fn png(img: &image::RgbImage) -> Result<Vec<u8>, ApiError> {
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| ApiError::new(500, format!("cannot encode the picture: {e}")))?;
    Ok(bytes)
}

/// A map's description for the page.
pub fn map_json(m: &LoadedMap) -> Value {
    let uncertain = m.map.cells().iter().filter(|c| c.is_uncertain()).count();
    json!({
        "id": m.id,
        "name": m.name,
        "width": m.map.width(),
        "height": m.map.height(),
        "uncertain": uncertain,
        "masses": m.evidence.is_some(),
        "rules": m.rules,
        "picture": format!("/api/maps/{}/fused.png", m.id),
    })
}

/// The page's program as one root file.
fn roots(rules: &str) -> [Root; 1] {
    [Root { includes: Includes::Builtin, ..Root::text(RULES_NAME, rules) }]
}

/// The diagnostics of the page's program, as `gridlore check --format json` reports them.
pub fn check(rules: &str) -> Report {
    report::analyse(&roots(rules), &[]).0
}

/// How the playground solves.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Each solve's timeout.
    pub timeout: Option<std::time::Duration>,
    /// Each solve's memory limit.
    pub memory_limit: Option<u64>,
    /// Each solve's worker threads.
    pub threads: usize,
}

/// Solves `map` with the page's program.
///
/// # Errors
/// The program's diagnostics (400) when it has errors; the engine's error (400: a hard rule the map contradicts, the
/// map too large for the memory limit, a timeout while grounding).
pub fn solve(map: Arc<LoadedMap>, rules: &str, limits: &Limits) -> Result<Solved, ApiError> {
    let (diagnostics, checked) = report::analyse(&roots(rules), &[]);
    let Some(checked) = checked else {
        let n = diagnostics.errors;
        return Err(ApiError {
            diagnostics: Some(diagnostics),
            ..ApiError::bad(format!("the rules have {n} error{}", if n == 1 { "" } else { "s" }))
        });
    };
    let options = DeriveOptions {
        solve: SolveOptions { threads: limits.threads, timeout: limits.timeout, ..SolveOptions::default() },
        memory_limit: limits.memory_limit,
        evidence: map.evidence.clone(),
        ..DeriveOptions::default()
    };
    let run = derive::run(&checked.program, &map.map, &options).map_err(|e| ApiError::of(400, &e))?;
    let picture = png(&categorical_image(&run.derivation.derived, 1))?;
    Ok(Solved { program: checked.program, map, run, picture, warnings: diagnostics })
}

/// What the page shows of a solve with id `id`: the figures of `gridlore solve --json`, its text, the warnings.
pub fn solved_json(id: u64, s: &Solved) -> Value {
    let d = &s.run.derivation;
    let summary: Value = serde_json::from_str(&crate::report::solve_json(&s.map.map, d, 0.0)).unwrap_or(Value::Null);
    json!({
        "id": id,
        "map": map_json(&s.map),
        "summary": summary,
        "text": crate::report::solve_text(&s.map.name, &s.map.map, d, 0.0),
        "warnings": s.warnings,
        "picture": format!("/api/solves/{id}/derived.png"),
    })
}

/// The explanation of cell (`x`, `y`) of a solve: the text of `gridlore explain --cell X,Y`, and its JSON.
///
/// # Errors
/// A cell outside the map (400).
pub fn explain(s: &Solved, x: u32, y: u32) -> Result<Value, ApiError> {
    let (w, h) = (s.map.map.width(), s.map.map.height());
    if x >= w || y >= h {
        return Err(ApiError::bad(format!("cell ({x},{y}) is outside the map: it is {w} × {h}")));
    }
    let report = explain_cell(&s.program, &s.map.map, &s.run, Cell::new(x, y), DEFAULT_MASS_SCALE);
    Ok(json!({ "cell": [x, y], "text": cell_text(&report), "report": report }))
}
