//! Type checking of parsed rule programs into the IR.
//!
//! [`check`] resolves names, computes parameter values (with `--set`
//! overrides), types every expression and collects all errors, sorted by
//! position. [`load`] runs parse and check on source text and renders every
//! problem together with the source attached.

mod compare;
mod domain;
mod error;
mod expr;
mod limits;
mod lint;
mod mass;
mod modules;
mod params;
pub(crate) mod print;
mod reach;
pub mod report;
mod revise;
mod rules;
mod scope;
mod sources;
mod stencils;
mod types;

pub use error::{CheckError, CheckWarning, Kind, OverrideProblem, ValueProblem};
pub use limits::*;
pub use modules::{Includes, Root, BUILTIN, MAX_INCLUDE_BYTES, MAX_INCLUDE_DEPTH};
pub use reach::Reach;
pub use sources::{SourceFile, Sources};
pub use types::Type;
// The words the checker resolves, for the language server's completion and hover.
#[cfg_attr(not(feature = "lsp"), allow(unused_imports))]
pub(crate) use domain::SHAPES;
#[cfg_attr(not(feature = "lsp"), allow(unused_imports))]
pub(crate) use rules::STATE_WORDS;

use crate::ast;
use crate::diag::Spanned;
use crate::ir;
use crate::parse::ParseError;
use miette::Diagnostic;
use std::collections::BTreeMap;
use thiserror::Error;

/// A program that passed the checker, with the warnings found on the way.
#[derive(Clone, Debug, PartialEq)]
pub struct Checked {
    /// The checked program, with parameter values (and `--set` overrides) resolved.
    pub program: ir::Program,
    /// The warnings, sorted by position.
    pub warnings: Vec<CheckWarning>,
    /// The files the program was read from, which the spans of warnings and
    /// of the IR index (empty from [`check`], which reads no file).
    pub sources: Sources,
}

/// Checks a parsed program; `overrides` are `--set NAME=VALUE` pairs.
///
/// # Errors
/// Every [`CheckError`] found, sorted by position: e.g. an unknown name, a type mismatch, a bad stencil, or an override
/// naming no parameter ([`CheckError::UnknownOverride`]) or with a bad value ([`CheckError::OverrideValue`]).
pub fn check(file: &ast::File, overrides: &[(String, String)]) -> Result<Checked, Vec<CheckError>> {
    let mut checker = Checker::default();
    checker.run(file, overrides);
    let Checker { params, stencils, rules, revisions, mut errors, mut warnings, .. } = checker;
    if !errors.is_empty() {
        errors.sort_by_key(CheckError::offset);
        return Err(errors);
    }
    warnings.sort_by_key(CheckWarning::offset);
    Ok(Checked { program: ir::Program { params, stencils, rules, revisions }, warnings, sources: Sources::default() })
}

/// Why a program could not be loaded: a syntax error, or every check error
/// (without the source; [`load`] attaches it for rendering).
#[derive(Clone, Debug, PartialEq, Error, Diagnostic)]
pub enum Failure {
    /// `rule r weight 1 { then }`: a file is not a program (its syntax errors, parsing resumed at each next declaration).
    #[error("{} syntax error(s) in the rule program", .0.len())]
    #[diagnostic(code(gridlore::parse::failed))]
    Parse(#[related] Vec<ParseError>),
    /// `rule r weight 1 { then cell(here) is emty }`: a well-formed program with errors, all of them, in source order.
    #[error("{} error(s) in the rule program", .0.len())]
    #[diagnostic(code(gridlore::check::failed))]
    Check(#[related] Vec<CheckError>),
}

impl Failure {
    /// The diagnostics, in source order.
    pub fn diagnostics(&self) -> Vec<&dyn Diagnostic> {
        match self {
            Failure::Parse(errors) => errors.iter().map(|e| e as &dyn Diagnostic).collect(),
            Failure::Check(errors) => errors.iter().map(|e| e as &dyn Diagnostic).collect(),
        }
    }
}

/// Parses and checks `source` and the files it includes (relative paths from
/// the working directory), keeping the diagnostics as data.
///
/// # Errors
/// Those of [`analyse_roots`].
pub fn analyse(source: &str, overrides: &[(String, String)]) -> Result<Checked, Failure> {
    analyse_roots(&[Root::text("rules", source)], overrides).1
}

/// Reads the root files and their includes, then checks the whole program;
/// the files come back either way, to locate the diagnostics.
///
/// # Errors
/// [`Failure::Parse`] with the syntax errors of every file, else [`Failure::Check`] with the includes that could not
/// be read, else with every check error.
pub fn analyse_roots(roots: &[Root], overrides: &[(String, String)]) -> (Sources, Result<Checked, Failure>) {
    let loaded = modules::read(roots);
    let result = if !loaded.parse_errors.is_empty() {
        Err(Failure::Parse(loaded.parse_errors))
    } else if !loaded.include_errors.is_empty() {
        Err(Failure::Check(loaded.include_errors))
    } else {
        check(&loaded.file, overrides)
            .map(|checked| Checked { sources: loaded.sources.clone(), ..checked })
            .map_err(Failure::Check)
    };
    (loaded.sources, result)
}

/// Parses and checks `source` (named `name` in messages); on failure every
/// error is kept together, with the source attached for rendering.
///
/// # Errors
/// [`LoadFailure`]: the syntax error, or every check error.
pub fn load(name: &str, source: &str, overrides: &[(String, String)]) -> Result<Checked, LoadFailure> {
    load_roots(&[Root::text(name, source)], overrides)
}

/// [`load`] for a program of several root files (`--rules A --rules B`) and their includes.
///
/// # Errors
/// [`LoadFailure`]: the syntax errors, the includes that could not be read, or every check error.
pub fn load_roots(roots: &[Root], overrides: &[(String, String)]) -> Result<Checked, LoadFailure> {
    let (sources, result) = analyse_roots(roots, overrides);
    result.map_err(|failure| {
        let errors: Vec<Problem> = match failure {
            Failure::Parse(errors) => errors.into_iter().map(Problem::Parse).collect(),
            Failure::Check(errors) => errors.into_iter().map(Problem::Check).collect(),
        };
        let names: Vec<&str> = roots.iter().map(|r| r.name.as_str()).collect();
        LoadFailure { summary: summary(&names.join(" + "), errors.len()), source_code: sources, errors }
    })
}

fn summary(name: &str, count: usize) -> String {
    if count == 1 {
        format!("`{name}` has an error")
    } else {
        format!("`{name}` has {count} errors")
    }
}

/// Every error of one file, rendered against its source: `check::load("r.rules", "rule r { }", &[])`.
#[derive(Debug, Error, Diagnostic)]
#[error("{summary}")]
pub struct LoadFailure {
    summary: String,
    #[source_code]
    source_code: Sources,
    #[related]
    errors: Vec<Problem>,
}

impl LoadFailure {
    /// The syntax errors of the one file `text`, named `name`, rendered as `check` renders
    /// them (for `gridlore fmt`, which refuses a file that does not parse).
    pub fn syntax(name: &str, text: &str, errors: Vec<ParseError>) -> LoadFailure {
        LoadFailure {
            summary: summary(name, errors.len()),
            source_code: Sources::single(name, text),
            errors: errors.into_iter().map(Problem::Parse).collect(),
        }
    }
}

#[derive(Debug, Error, Diagnostic)]
enum Problem {
    #[error(transparent)]
    #[diagnostic(transparent)]
    Parse(ParseError),
    #[error(transparent)]
    #[diagnostic(transparent)]
    Check(CheckError),
}

/// What a program-level name refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Global {
    Param(usize),
    Stencil(usize),
    /// A declaration with errors: uses of it are not reported again.
    Broken,
}

/// The state of one checking run.
#[derive(Default)]
struct Checker {
    params: Vec<ir::Param>,
    stencils: Vec<ir::Stencil>,
    rules: Vec<ir::Rule>,
    revisions: Vec<ir::Revision>,
    /// Parameters and stencils by name, with the span of the declaration's name.
    globals: BTreeMap<String, (Global, crate::diag::Span)>,
    rule_names: BTreeMap<String, crate::diag::Span>,
    used_params: Vec<bool>,
    errors: Vec<CheckError>,
    warnings: Vec<CheckWarning>,
    /// Every variable bound anywhere: (name, rule name).
    bound_anywhere: Vec<(String, String)>,
}

impl Checker {
    fn run(&mut self, file: &ast::File, overrides: &[(String, String)]) {
        for item in &file.items {
            match item {
                ast::Item::Param(p) => self.declare_param(p),
                ast::Item::Stencil(s) => self.declare_stencil(s),
                ast::Item::Include(i) => self.errors.push(CheckError::Misplaced {
                    what: "`include` is resolved when the program is read from files".into(),
                    span: i.span.into(),
                    label: "not read".into(),
                    help: "check the program with `check::load` or `check::load_roots`, which read included files"
                        .into(),
                }),
                ast::Item::Rule(_) | ast::Item::Override(_) | ast::Item::Revise(_) => {}
            }
        }
        for item in &file.items {
            if let ast::Item::Override(o) = item {
                self.declare_override(o);
            }
        }
        self.apply_overrides(overrides);
        self.used_params = vec![false; self.params.len()];
        for item in &file.items {
            if let ast::Item::Rule(r) = item {
                for (name, _) in scope::bound_names(r) {
                    self.bound_anywhere.push((name, r.name.node.clone()));
                }
            }
        }
        for item in &file.items {
            match item {
                ast::Item::Rule(r) => self.check_rule(r),
                ast::Item::Revise(r) => self.check_revise(r),
                _ => {}
            }
        }
        self.lint_fixed_cells();
        for (param, used) in self.params.iter().zip(&self.used_params) {
            if !used {
                self.warnings.push(CheckWarning::UnusedParameter { name: param.name.clone(), span: param.span.into() });
            }
        }
    }

    /// Records a parameter or stencil name; false (and an error) if it is taken.
    fn claim_global(&mut self, name: &Spanned<String>, kind: &'static str) -> bool {
        if let Some((_, first)) = self.globals.get(&name.node) {
            self.errors.push(CheckError::DuplicateName {
                kind,
                name: name.node.clone(),
                span: name.span.into(),
                first: (*first).into(),
                help: "rename one of them; parameters and stencils share one set of names",
            });
            return false;
        }
        true
    }
}
