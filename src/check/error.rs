//! Errors and warnings of the check stage. All of them are collected and
//! reported together, sorted by position.

use super::types::Type;
use miette::{Diagnostic, SourceSpan};
use thiserror::Error;

/// A mistake in a rule program that stops it from being used.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq, Eq)]
pub enum CheckError {
    #[error("unknown {kind} `{name}`")]
    #[diagnostic(code(gridlore::check::unknown_name))]
    UnknownName {
        kind: &'static str,
        name: String,
        #[label("not defined")]
        span: SourceSpan,
        #[help]
        help: Option<String>,
    },

    #[error("unknown state `{name}`")]
    #[diagnostic(code(gridlore::check::unknown_state))]
    UnknownState {
        name: String,
        #[label("not a state")]
        span: SourceSpan,
        #[help]
        help: String,
    },

    #[error("a guard cannot read the assumed state `{text}`")]
    #[diagnostic(
        code(gridlore::check::assumed_in_guard),
        help("the guard decides where the rule applies, before any cell is assumed; read the input map with `fused(...)`, or move the test to `then`")
    )]
    AssumedInGuard {
        text: String,
        #[label("assumed state read in `when`")]
        span: SourceSpan,
    },

    #[error("expected {expected}, found {found}")]
    #[diagnostic(code(gridlore::check::type_mismatch))]
    TypeMismatch {
        expected: String,
        found: String,
        #[label("this is {found}")]
        span: SourceSpan,
        #[help]
        help: Option<String>,
    },

    #[error("`{text}` is above 100%")]
    #[diagnostic(
        code(gridlore::check::ratio_above_one),
        help("a ratio is a share of a pattern's cells, between 0% and 100%")
    )]
    RatioAboveOne {
        text: String,
        #[label("more than the whole pattern")]
        span: SourceSpan,
    },

    #[error("`{text}` divides by zero")]
    #[diagnostic(
        code(gridlore::check::zero_denominator),
        help("write a fraction with a positive denominator, such as `3/8`")
    )]
    ZeroDenominator {
        text: String,
        #[label("zero denominator")]
        span: SourceSpan,
    },

    #[error("weight `{text}` is not positive")]
    #[diagnostic(code(gridlore::check::weight_not_positive))]
    WeightNotPositive {
        text: String,
        #[label("must be at least 1")]
        span: SourceSpan,
        #[help]
        help: String,
    },

    #[error("duplicate {kind} `{name}`")]
    #[diagnostic(code(gridlore::check::duplicate_name))]
    DuplicateName {
        kind: &'static str,
        name: String,
        #[label("again here")]
        span: SourceSpan,
        #[label("first here")]
        first: SourceSpan,
        #[help]
        help: &'static str,
    },

    #[error("row of stencil `{stencil}` has {width} cells, the first row has {expected}")]
    #[diagnostic(
        code(gridlore::check::ragged_stencil),
        help("pad rows with `.` so that every row has the same length")
    )]
    RaggedStencil {
        stencil: String,
        width: usize,
        expected: usize,
        #[label("{width} cells")]
        span: SourceSpan,
    },

    #[error("stencil `{stencil}` uses the character `{ch}`")]
    #[diagnostic(
        code(gridlore::check::stencil_character),
        help("draw cells with letters or digits (one per group) and the rest with `.`")
    )]
    StencilCharacter {
        stencil: String,
        ch: char,
        #[label("neither a group name nor `.`")]
        span: SourceSpan,
    },

    #[error("stencil `{stencil}` has no cells")]
    #[diagnostic(code(gridlore::check::empty_stencil), help("mark the stencil's cells with letters or digits"))]
    EmptyStencil {
        stencil: String,
        #[label("drawn with `.` only")]
        span: SourceSpan,
    },

    #[error("{what} is {value}, outside {min}..={max}")]
    #[diagnostic(code(gridlore::check::size_out_of_range))]
    SizeOutOfRange {
        what: String,
        value: i128,
        min: i64,
        max: i64,
        #[label("out of range")]
        span: SourceSpan,
        #[help]
        help: String,
    },

    #[error("stencil `{stencil}` has no group `{group}`")]
    #[diagnostic(code(gridlore::check::unknown_group))]
    UnknownGroup {
        stencil: String,
        group: String,
        #[label("not in the drawing")]
        span: SourceSpan,
        #[help]
        help: String,
    },

    #[error("`{name}` is bound in rule `{rule}`, not in this one")]
    #[diagnostic(
        code(gridlore::check::binder_outside_rule),
        help("variables are local to their rule; bind `{name}` here with `for some {name} in ...` or a quantifier")
    )]
    BinderOutsideRule {
        name: String,
        rule: String,
        #[label("not bound in this rule")]
        span: SourceSpan,
    },

    #[error("`{name}` is not in scope here")]
    #[diagnostic(
        code(gridlore::check::out_of_scope),
        help("a variable of `count`, `all`, `any` or `some` exists only inside its parentheses")
    )]
    OutOfScope {
        name: String,
        #[label("used here")]
        span: SourceSpan,
        #[label("bound only inside this")]
        bound: SourceSpan,
    },

    #[error("`{name}` takes {expected}, found {found}")]
    #[diagnostic(code(gridlore::check::arity))]
    Arity {
        name: String,
        expected: &'static str,
        found: usize,
        #[label("wrong number of arguments")]
        span: SourceSpan,
        #[help]
        help: String,
    },

    #[error("`at (dx, dy)` applies only to `rect`")]
    #[diagnostic(
        code(gridlore::check::misplaced_offset),
        help("shift a rectangle with `rect(w, h) at (dx, dy)`; other patterns are centred on the cell")
    )]
    MisplacedOffset {
        #[label("not a rectangle")]
        span: SourceSpan,
    },

    #[error("unknown parameter `{name}` in `--set`")]
    #[diagnostic(code(gridlore::check::unknown_override))]
    UnknownOverride {
        name: String,
        #[label("not a parameter")]
        span: Option<SourceSpan>,
        #[help]
        help: String,
    },

    #[error("`--set {name}={value}`: {problem}")]
    #[diagnostic(code(gridlore::check::override_value))]
    OverrideValue {
        name: String,
        value: String,
        problem: String,
        #[label("`{name}` is declared here")]
        span: SourceSpan,
        #[help]
        help: String,
    },
}

impl CheckError {
    /// The byte offset to sort by; errors without a position come first.
    pub fn offset(&self) -> usize {
        self.labels().and_then(|mut labels| labels.next()).map_or(0, |l| l.offset())
    }
}

/// A likely mistake that does not stop the program from being used.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq, Eq)]
pub enum CheckWarning {
    #[error("parameter `{name}` is never used")]
    #[diagnostic(code(gridlore::check::unused_parameter), severity(Warning), help("remove it, or use it in a rule"))]
    UnusedParameter {
        name: String,
        #[label("declared here")]
        span: SourceSpan,
    },

    #[error("rule `{rule}` can never fire: {reason}")]
    #[diagnostic(
        code(gridlore::check::never_fires),
        severity(Warning),
        help("the guard is false at every cell, so the rule has no instances")
    )]
    NeverFires {
        rule: String,
        reason: String,
        #[label("never true")]
        span: SourceSpan,
    },

    #[error("rule `{rule}` can never hold: {reason}")]
    #[diagnostic(
        code(gridlore::check::never_holds),
        severity(Warning),
        help("the body is false whatever the assumed states, so every instance is falsified")
    )]
    NeverHolds {
        rule: String,
        reason: String,
        #[label("never true")]
        span: SourceSpan,
    },
}

impl CheckWarning {
    pub fn offset(&self) -> usize {
        self.labels().and_then(|mut labels| labels.next()).map_or(0, |l| l.offset())
    }
}

/// What is wrong with a parameter value, shared by declarations and `--set`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum ValueProblem {
    WrongType { expected: Type, found: Type },
    AboveOne,
    ZeroDenominator,
    NotPositive,
    TooLarge,
}

impl ValueProblem {
    pub(super) fn describe(&self) -> String {
        match self {
            ValueProblem::WrongType { expected, found } => {
                format!("expected {expected}, found {found}")
            }
            ValueProblem::AboveOne => "the ratio is above 100%".into(),
            ValueProblem::ZeroDenominator => "the fraction divides by zero".into(),
            ValueProblem::NotPositive => "a weight must be at least 1".into(),
            ValueProblem::TooLarge => "the number is too large".into(),
        }
    }
}

/// The `Type` of a literal's form, for messages.
pub(super) fn type_hint(ty: Type) -> &'static str {
    match ty {
        Type::Int => "an integer such as `5`",
        Type::Ratio => "a ratio such as `70%`, `3/8` or `0.7`",
        Type::Weight => "a positive integer such as `10`",
        _ => "a number",
    }
}
