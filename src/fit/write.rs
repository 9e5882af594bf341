//! The fitted rules file: the root file with the fitted values written over
//! its defaults, a comment block saying how they were found, and `override
//! param` lines for parameters declared in included files.

use super::objective::Objective;
use super::{Fit, MapResult};
use crate::ast::{IncludeTarget, Item};
use crate::check::{self, LoadFailure, Root};
use crate::diag::Span;
use crate::eval::metrics::Counts;
use crate::ir::Value;
use crate::parse::{self, ParseError};
use std::path::{Path, PathBuf};

/// The first line of the comment block; a block that starts a file is replaced on the next fit.
pub const BEGIN: &str = "# ── fitted by `gridlore fit` ─────────────────────────────────────────────";
/// The last line of the comment block.
pub const END: &str = "# ── end of fit ───────────────────────────────────────────────────────────";

/// Why the fitted file could not be written.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum WriteError {
    /// The root file does not parse (it did when the fit started).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Parse(#[from] ParseError),
    /// The written text does not check: a bug, or a value outside a range.
    #[error("the fitted rules do not check")]
    #[diagnostic(code(gridlore::fit::fitted_unchecked))]
    Unchecked(#[related] Vec<LoadFailure>),
    /// A parameter reads back with another value than the fitted one.
    #[error("internal error: `{name}` reads back as {found} from the fitted rules, not {fitted}")]
    #[diagnostic(code(gridlore::fit::readback), help("this is a bug in gridlore; please report it with the rules"))]
    Readback {
        /// The parameter.
        name: String,
        /// What was written.
        fitted: String,
        /// What the file gives.
        found: String,
    },
}

/// The text of `root` with every parameter of `values` set: a declaration
/// (or its last `override`) in the root gets the value in place, comments and
/// layout kept; a parameter of an included file gets an `override param` line
/// at the end. Relative includes are rewritten to work from `output`'s folder.
/// `header` lines (comments) replace a fit's block at the top. The text is
/// checked before it is returned, and every value must read back unchanged.
///
/// # Errors
/// [`WriteError`]: the text does not check (a value outside its range, say).
pub fn fitted_source(
    root: &Root,
    output: &Path,
    values: &[(String, Value)],
    header: &[String],
) -> Result<String, WriteError> {
    let text = &root.text;
    let file = parse::parse(text)?;
    let mut edits: Vec<(Span, String)> = Vec::new();
    let mut appended = Vec::new();
    for (name, value) in values {
        let last_override = file.items.iter().rev().find_map(|item| match item {
            Item::Override(o) if &o.name.node == name => Some(o.value.span),
            _ => None,
        });
        let declared = file.items.iter().find_map(|item| match item {
            Item::Param(p) if &p.name.node == name => Some(p.value.span),
            _ => None,
        });
        match last_override.or(declared) {
            Some(span) => edits.push((span, value.to_string())),
            None => appended.push(format!("override param {name} = {value}")),
        }
    }
    let from = root_dir(root);
    let to = folder_of(output);
    for item in &file.items {
        if let Item::Include(include) = item {
            if let IncludeTarget::Path(path) = &include.target {
                if let Some(moved) = relocated(&path.node, &from, &to) {
                    edits.push((path.span, moved));
                }
            }
        }
    }
    edits.sort_by_key(|(span, _)| std::cmp::Reverse(span.start));
    let mut body = text.clone();
    for (span, new) in edits {
        body.replace_range(span.start..span.end, &new);
    }
    let body = without_block(&body);
    let mut out = String::new();
    for line in header {
        out.push_str(line);
        out.push('\n');
    }
    out.push_str(body);
    if !appended.is_empty() {
        if !out.ends_with('\n') {
            out.push('\n');
        }
        out.push_str("\n# Fitted values of parameters declared in included files.\n");
        for line in appended {
            out.push_str(&line);
            out.push('\n');
        }
    }
    let reread = Root { path: Some(output.to_path_buf()), ..Root::text(output.display().to_string(), out.clone()) };
    let program = check::load_roots(&[reread], &[]).map_err(|e| WriteError::Unchecked(vec![e]))?.program;
    for (name, value) in values {
        let found = program.params.iter().find(|p| &p.name == name).map(|p| p.value);
        if found != Some(*value) {
            return Err(WriteError::Readback {
                name: name.clone(),
                fitted: value.to_string(),
                found: found.map_or_else(|| "missing".into(), |v| v.to_string()),
            });
        }
    }
    Ok(out)
}

/// The values a fitted file holds: the user's `--set`s (the fit was made
/// against them), then every fitted value (which wins over a `--set` of the same name).
///
/// # Errors
/// The program of `roots` with `overrides` does not check (it did when the fit started).
pub fn values_to_write(
    roots: &[Root],
    overrides: &[(String, String)],
    fit: &Fit,
) -> Result<Vec<(String, Value)>, super::FitError> {
    let program = check::load_roots(roots, overrides).map_err(Box::new)?.program;
    let fitted = |name: &str| fit.knobs.iter().any(|k| k.name == name);
    let mut values: Vec<(String, Value)> =
        program.params.iter().filter(|p| p.overridden && !fitted(&p.name)).map(|p| (p.name.clone(), p.value)).collect();
    values.extend(fit.knobs.iter().map(|k| (k.name.clone(), k.fitted)));
    Ok(values)
}

/// `text` without a fit's comment block at its start.
fn without_block(text: &str) -> &str {
    let Some(rest) = text.strip_prefix(BEGIN) else { return text };
    match rest.find(END) {
        Some(at) => rest[at + END.len()..].trim_start_matches(['\r', '\n']),
        None => text,
    }
}

/// The folder relative includes of `root` start from.
fn root_dir(root: &Root) -> PathBuf {
    match &root.path {
        Some(p) => folder_of(p),
        None => PathBuf::from("."),
    }
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The include path `path`, written in a file in `from`, as seen from `to`;
/// `None` when it need not change (absolute, or the same folder).
fn relocated(path: &str, from: &Path, to: &Path) -> Option<String> {
    let p = Path::new(path);
    if p.is_absolute() {
        return None;
    }
    let (from, to) = (absolute(from), absolute(to));
    if from == to {
        return None;
    }
    let target = from.join(p);
    let rel = pathdiff::diff_paths(&target, &to).unwrap_or(target);
    Some(rel.to_string_lossy().replace('\\', "/"))
}

fn absolute(dir: &Path) -> PathBuf {
    dir.canonicalize().unwrap_or_else(|_| std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf()))
}

/// The comment block of a fit: objective and search, the scores before and
/// after on the training and validation maps, every parameter with the values
/// tried. No seconds: the same fit writes the same bytes.
pub fn header(fit: &Fit) -> Vec<String> {
    let o = fit.objective;
    let mut lines = vec![BEGIN.to_string()];
    let guard = match o {
        Objective::Cord => String::new(),
        _ => format!(
            ", with CorD at most {} below the start's {}",
            plural(fit.max_cord_loss, "point"),
            match fit.cord_guard {
                super::CordGuard::EachMap => "on each map",
                super::CordGuard::Pooled => "pooled",
            }
        ),
    };
    let at = if o == Objective::Precise {
        format!(
            " at precision floor {:.2} % (a wrong cell costs {:.2} right ones)",
            100.0 * fit.precision_floor,
            super::objective::wrong_cost(fit.precision_floor)
        )
    } else {
        String::new()
    };
    lines.push(format!("# Objective: {}{at}{guard}; the training maps' cells pooled.", o.label()));
    let stop = match fit.stop {
        super::Stop::Converged => "converged".to_string(),
        super::Stop::Budget => "stopped by --budget".to_string(),
        super::Stop::Rounds => format!("stopped after --rounds {}", fit.rounds),
        super::Stop::Unsearched => "not searched: every setting tried besides the start failed".to_string(),
    };
    lines.push(format!(
        "# Compass search: {}, {} scored ({} failed), {stop}; {}, seed {}.",
        plural(fit.rounds as f64, "round"),
        plural(fit.candidates as f64, "setting"),
        fit.failed,
        plural(fit.restarts as f64, "restart"),
        fit.seed
    ));
    push_maps(&mut lines, "train", o, &fit.train);
    push_maps(&mut lines, "validate", o, &fit.validate);
    let width = fit.knobs.iter().map(|k| k.name.len()).max().unwrap_or(0);
    for k in &fit.knobs {
        let tried: Vec<String> = k.tried.iter().map(ToString::to_string).collect();
        lines.push(format!(
            "# {:width$}  {} → {}  (in {}..{}; tried {})",
            k.name,
            k.start,
            k.fitted,
            k.low,
            k.high,
            tried.join(", ")
        ));
    }
    lines.push(END.to_string());
    lines
}

fn push_maps(lines: &mut Vec<String>, what: &str, o: Objective, maps: &[MapResult]) {
    if maps.is_empty() {
        return;
    }
    let before = super::objective::pooled(maps.iter().map(|m| &m.before));
    let after = super::objective::pooled(maps.iter().map(|m| &m.after));
    lines.push(format!("# {what} ({} pooled): {}", plural(maps.len() as f64, "map"), change(o, &before, &after)));
    for m in maps {
        lines.push(format!("#   {}: {}", m.name, change(o, &m.before, &m.after)));
    }
}

/// `ACC 78.0 % → 88.1 %, CorD 33.0 % → 34.1 %, WroD 9.3 % → 4.6 %` (the objective first;
/// [`Objective::Precise`], which depends on its floor, is told by ACC, CorD and WroD).
pub fn change(o: Objective, before: &Counts, after: &Counts) -> String {
    let mut figures = if o == Objective::Precise { Vec::new() } else { vec![o] };
    for f in [Objective::Acc, Objective::Cord] {
        if !figures.contains(&f) {
            figures.push(f);
        }
    }
    let mut parts: Vec<String> = figures
        .iter()
        .map(|f| format!("{} {} → {}", f.label(), percent(f.score(before)), percent(f.score(after))))
        .collect();
    parts.push(format!("WroD {} → {}", percent(before.metrics().wro_d), percent(after.metrics().wro_d)));
    parts.join(", ")
}

/// `1 point`, `2 points`, `0.5 points`.
fn plural(n: f64, word: &str) -> String {
    if n == 1.0 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

fn percent(v: Option<f64>) -> String {
    v.map_or_else(|| "undefined".into(), |v| format!("{:.1} %", v * 100.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root(text: &str) -> Root {
        Root::text("r.rules", text)
    }

    #[test]
    fn values_replace_defaults_in_place_and_included_ones_are_overridden() {
        let r = root("include office\n# mine\nparam w_x: weight = 3 in 1..9   # keep me\n");
        let values = vec![("w_x".to_string(), Value::Weight(7)), ("w_wall".to_string(), Value::Weight(12))];
        let out = fitted_source(&r, Path::new("out.rules"), &values, &["# head".to_string()]);
        let out = out.unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            out,
            "# head\ninclude office\n# mine\nparam w_x: weight = 7 in 1..9   # keep me\n\n\
             # Fitted values of parameters declared in included files.\noverride param w_wall = 12\n"
        );
    }

    #[test]
    fn the_last_override_in_the_root_gets_the_value() {
        let r = root("param a: int = 2 in 1..9\noverride param a = 3\noverride param a = 4\n");
        let out = fitted_source(&r, Path::new("o.rules"), &[("a".into(), Value::Int(8))], &[]);
        assert_eq!(out.ok().as_deref(), Some("param a: int = 2 in 1..9\noverride param a = 3\noverride param a = 8\n"));
    }

    #[test]
    fn a_value_outside_its_range_is_refused() {
        let r = root("param a: int = 2 in 1..9\n");
        let out = fitted_source(&r, Path::new("o.rules"), &[("a".into(), Value::Int(10))], &[]);
        assert!(matches!(out, Err(WriteError::Unchecked(_))), "{out:?}");
    }

    #[test]
    fn an_earlier_block_is_replaced() {
        let text = format!("{BEGIN}\n# old\n{END}\nparam a: int = 2\n");
        let out = fitted_source(&root(&text), Path::new("o.rules"), &[], &[BEGIN.into(), END.into()]);
        assert_eq!(out.ok(), Some(format!("{BEGIN}\n{END}\nparam a: int = 2\n")));
    }

    #[test]
    fn relative_includes_follow_the_output() {
        assert_eq!(
            relocated("lib/a.rules", Path::new("/x/rules"), Path::new("/x/out")).as_deref(),
            Some("../rules/lib/a.rules")
        );
        assert_eq!(relocated("a.rules", Path::new("/x"), Path::new("/x")), None);
        assert_eq!(relocated("/abs/a.rules", Path::new("/x"), Path::new("/y")), None);
    }
}
