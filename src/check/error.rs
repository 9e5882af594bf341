//! Errors and warnings of the check stage. All of them are collected and
//! reported together, sorted by position.

use super::types::Type;
use miette::{Diagnostic, SourceSpan};
use std::fmt;
use thiserror::Error;

/// A mistake in a rule program that stops it from being used.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq, Eq)]
pub enum CheckError {
    /// A name that nothing declares: `lines(wall_lenn)`, `placements(chiar)`.
    #[error("unknown {kind} `{name}`")]
    #[diagnostic(code(gridlore::check::unknown_name))]
    UnknownName {
        /// What was looked up: `"variable"`, `"parameter"`, `"stencil"`, `"type"`, `"direction"`, ...
        kind: &'static str,
        /// The name as written.
        name: String,
        /// Where the name is used.
        #[label("not defined")]
        span: SourceSpan,
        /// The suggestion shown under the message: the closest known name, or how to declare one.
        #[help]
        help: Option<String>,
    },

    /// A state that is not `empty`, `occupied`, `unknown` or `conflict`: `cell(here) is free`.
    #[error("unknown state `{name}`")]
    #[diagnostic(code(gridlore::check::unknown_state))]
    UnknownState {
        /// The word as written, such as `free`.
        name: String,
        /// Where the word stands.
        #[label("not a state")]
        span: SourceSpan,
        /// The suggestion shown under the message: the closest state, or the list of states.
        #[help]
        help: String,
    },

    /// `when cell(n) is empty`: a guard reads the map, not the assumed states.
    #[error("a guard cannot read the assumed state `{text}`")]
    #[diagnostic(
        code(gridlore::check::assumed_in_guard),
        help("the guard decides where the rule applies, before any cell is assumed; read the input map with `fused(...)`, or move the test to `then`")
    )]
    AssumedInGuard {
        /// The read as the message shows it: `cell(here)` or `cell(NAME)`.
        text: String,
        /// The `cell(...)` read in the guard.
        #[label("assumed state read in `when`")]
        span: SourceSpan,
    },

    /// A value of the wrong kind: `lines(wall_ratio)` for a ratio parameter, `for some w in moore(1)`.
    #[error("expected {expected}, found {found}")]
    #[diagnostic(code(gridlore::check::type_mismatch))]
    TypeMismatch {
        /// What the place needs.
        expected: Kind,
        /// What was written there.
        found: Kind,
        /// Where the value of the wrong kind stands.
        #[label("this is {found}")]
        span: SourceSpan,
        /// The suggestion shown under the message, if any.
        #[help]
        help: Option<String>,
    },

    /// `param wall_len: int = 2 in 3..40`: a value outside the parameter's range, or a range whose low end is above its high end.
    #[error("`{text}` is outside the range {range}")]
    #[diagnostic(
        code(gridlore::check::outside_range),
        help(
            "a parameter's value lies in its declared range (both ends included): change the value or widen the range"
        )
    )]
    OutsideRange {
        /// The value as written.
        text: String,
        /// The range, as `3..40`.
        range: String,
        /// Where the value is written.
        #[label("outside {range}")]
        span: SourceSpan,
    },

    /// `param wall_ratio: ratio = 70% in 95%..50%`.
    #[error("the range `{range}` is empty: its low end is above its high end")]
    #[diagnostic(code(gridlore::check::empty_range), help("write the smaller value first: `LOW..HIGH`"))]
    EmptyRange {
        /// The range as written.
        range: String,
        /// Where the range is written.
        #[label("empty")]
        span: SourceSpan,
    },

    /// `param wall_ratio: ratio = 120%`.
    #[error("`{text}` is above 100%")]
    #[diagnostic(
        code(gridlore::check::ratio_above_one),
        help("a ratio is a share of a pattern's cells, between 0% and 100%")
    )]
    RatioAboveOne {
        /// The ratio as written, such as `120%`.
        text: String,
        /// Where the ratio is written.
        #[label("more than the whole pattern")]
        span: SourceSpan,
    },

    /// `param wall_ratio: ratio = 3/0`.
    #[error("`{text}` divides by zero")]
    #[diagnostic(
        code(gridlore::check::zero_denominator),
        help("write a fraction with a positive denominator, such as `3/8`")
    )]
    ZeroDenominator {
        /// The fraction as written, such as `3/0`.
        text: String,
        /// Where the fraction is written.
        #[label("zero denominator")]
        span: SourceSpan,
    },

    /// `rule r weight 0 { ... }`.
    #[error("weight `{text}` is not positive")]
    #[diagnostic(code(gridlore::check::weight_not_positive))]
    WeightNotPositive {
        /// The weight as written: the literal `0`, or the name of an `int` parameter that is 0.
        text: String,
        /// Where the weight is written.
        #[label("must be at least 1")]
        span: SourceSpan,
        /// The suggestion shown under the message.
        #[help]
        help: String,
    },

    /// Two declarations of one name: `param w: weight = 1` twice, two rules `wall`.
    #[error("duplicate {kind} `{name}`")]
    #[diagnostic(code(gridlore::check::duplicate_name))]
    DuplicateName {
        /// What the name belongs to: `"parameter"`, `"stencil"`, `"rule"` or `"direction"`.
        kind: &'static str,
        /// The name declared (or the direction listed) twice.
        name: String,
        /// Where the name appears again.
        #[label("again here")]
        span: SourceSpan,
        /// The first declaration (or listing) of the name.
        #[label("first here")]
        first: SourceSpan,
        /// The suggestion shown under the message.
        #[help]
        help: &'static str,
    },

    /// A stencil whose rows differ in length: `"L..L"` above `"L.L"`.
    #[error("row of stencil `{stencil}` has {width} cells, the first row has {expected}")]
    #[diagnostic(
        code(gridlore::check::ragged_stencil),
        help("pad rows with `.` so that every row has the same length")
    )]
    RaggedStencil {
        /// The stencil's name.
        stencil: String,
        /// The number of cells in this row.
        width: usize,
        /// The number of cells in the first row.
        expected: usize,
        /// The row whose length differs.
        #[label("{width} cells")]
        span: SourceSpan,
    },

    /// A stencil drawn with a character other than letters, digits and `.`: `".##."`.
    #[error("stencil `{stencil}` uses the character `{ch}`")]
    #[diagnostic(
        code(gridlore::check::stencil_character),
        help("draw cells with letters or digits (one per group) and the rest with `.`")
    )]
    StencilCharacter {
        /// The stencil's name.
        stencil: String,
        /// The first offending character of the row.
        ch: char,
        /// Where the character stands in the drawing.
        #[label("neither a group name nor `.`")]
        span: SourceSpan,
    },

    /// A stencil drawn with `.` only: `stencil blank { "..." }`.
    #[error("stencil `{stencil}` has no cells")]
    #[diagnostic(code(gridlore::check::empty_stencil), help("mark the stencil's cells with letters or digits"))]
    EmptyStencil {
        /// The stencil's name.
        stencil: String,
        /// The stencil's name in its declaration.
        #[label("drawn with `.` only")]
        span: SourceSpan,
    },

    /// A size, radius, offset or count past its limit: `moore(100000)`, `lines(0)`.
    #[error("{what} is {value}, outside {min}..={max}")]
    #[diagnostic(code(gridlore::check::size_out_of_range))]
    SizeOutOfRange {
        /// What is out of range, for the message, such as "the radius of `moore`" or "the offset".
        what: String,
        /// The value given; `i64::MAX + 1` for any number above `i64::MAX`.
        value: i128,
        /// The smallest allowed value.
        min: i64,
        /// The largest allowed value.
        max: i64,
        /// Where the value is written (for a stencil that is too large, the stencil's name).
        #[label("out of range")]
        span: SourceSpan,
        /// The suggestion shown under the message, naming the limit.
        #[help]
        help: String,
    },

    /// `p.X` where the stencil's drawing has no `X`.
    #[error("stencil `{stencil}` has no group `{group}`")]
    #[diagnostic(code(gridlore::check::unknown_group))]
    UnknownGroup {
        /// The stencil the window places.
        stencil: String,
        /// The group name as written after the `.`.
        group: String,
        /// Where the group name is used.
        #[label("not in the drawing")]
        span: SourceSpan,
        /// The suggestion shown under the message: the groups the stencil has.
        #[help]
        help: String,
    },

    /// A window variable used in a rule that does not bind it: `w` bound by `for some w` in another rule.
    #[error("`{name}` is bound in rule `{rule}`, not in this one")]
    #[diagnostic(
        code(gridlore::check::binder_outside_rule),
        help("variables are local to their rule; bind `{name}` here with `for some {name} in ...` or a quantifier")
    )]
    BinderOutsideRule {
        /// The variable's name.
        name: String,
        /// The rule that binds it.
        rule: String,
        /// Where the variable is used.
        #[label("not bound in this rule")]
        span: SourceSpan,
    },

    /// A quantifier's variable used outside its parentheses: `all(m in moore(1): true) and cell(m) is empty`.
    #[error("`{name}` is not in scope here")]
    #[diagnostic(
        code(gridlore::check::out_of_scope),
        help("a variable of `count`, `all`, `any` or `some` exists only inside its parentheses")
    )]
    OutOfScope {
        /// The variable's name.
        name: String,
        /// Where the variable is used, outside its quantifier.
        #[label("used here")]
        span: SourceSpan,
        /// The quantifier that binds it.
        #[label("bound only inside this")]
        bound: SourceSpan,
    },

    /// A shape with the wrong number of arguments: `moore(1, 2)`, `rect(3)`.
    #[error("`{name}` takes {expected}, found {found}")]
    #[diagnostic(code(gridlore::check::arity))]
    Arity {
        /// The shape's name, such as `moore`.
        name: String,
        /// The arguments the shape takes, in words: `"one argument"`, `"two arguments"` ...
        expected: &'static str,
        /// The number of arguments given.
        found: usize,
        /// The shape with its arguments.
        #[label("wrong number of arguments")]
        span: SourceSpan,
        /// The suggestion shown under the message, with an example call.
        #[help]
        help: String,
    },

    /// Integer arithmetic beyond 64 bits: `lines(9223372036854775807 + 1)`.
    #[error("the arithmetic overflows 64-bit integers")]
    #[diagnostic(
        code(gridlore::check::arithmetic_overflow),
        help("sizes and offsets are small numbers; check the parameters in this expression")
    )]
    ArithmeticOverflow {
        /// The operation that overflows.
        #[label("beyond ±9223372036854775807")]
        span: SourceSpan,
    },

    /// `rect(w / (k - k), 1)`: integer division by zero.
    #[error("division by zero")]
    #[diagnostic(code(gridlore::check::division_by_zero), help("the divisor is 0 with these parameter values"))]
    DivisionByZero {
        /// The divisor.
        #[label("this is 0")]
        span: SourceSpan,
    },

    /// `moore(1) at (0, 0)`: only `rect(w, h)` takes an offset.
    #[error("`at (dx, dy)` applies only to `rect`")]
    #[diagnostic(
        code(gridlore::check::misplaced_offset),
        help("shift a rectangle with `rect(w, h) at (dx, dy)`; other patterns are centred on the cell")
    )]
    MisplacedOffset {
        /// The `at (dx, dy)` after a pattern that is not `rect`.
        #[label("not a rectangle")]
        span: SourceSpan,
    },

    /// `count(a) * count(b)`, `count(a) / 2`: a comparison must stay linear in its counts.
    #[error("{what}")]
    #[diagnostic(code(gridlore::check::not_linear))]
    NotLinear {
        /// What is wrong, in words.
        what: String,
        /// The operation.
        #[label("not linear")]
        span: SourceSpan,
        /// How to write it instead.
        #[help]
        help: String,
    },

    /// A construct where it does not belong: `at` with `for each`, `moore(count(...))`,
    /// `lines(5) around n`, a count in a weight.
    #[error("{what}")]
    #[diagnostic(code(gridlore::check::misplaced))]
    Misplaced {
        /// What is wrong, in words.
        what: String,
        /// The construct.
        #[label("{label}")]
        span: SourceSpan,
        /// A short label under it.
        label: String,
        /// How to write it instead.
        #[help]
        help: String,
    },

    /// `include "walls.rules"` when there is no such file (or it is not UTF-8 text).
    #[error("cannot include `{path}`: {reason}")]
    #[diagnostic(code(gridlore::check::include_failed))]
    IncludeFailed {
        /// The path as written.
        path: String,
        /// Why it could not be read.
        reason: String,
        /// The quoted path.
        #[label("read from {resolved}")]
        span: SourceSpan,
        /// Where the path led, relative to the including file.
        resolved: String,
        /// The suggestion shown under the message.
        #[help]
        help: String,
    },

    /// A chain of includes deeper than [`crate::check::MAX_INCLUDE_DEPTH`]: `a.rules` includes `b.rules` includes ...
    #[error("includes nest more than {limit} files deep at `{path}`")]
    #[diagnostic(
        code(gridlore::check::includes_too_deep),
        help("include the shared files from one main file instead of each from the one before")
    )]
    IncludesTooDeep {
        /// The path as written.
        path: String,
        /// The deepest chain allowed.
        limit: usize,
        /// The include past the limit.
        #[label("file {} of the chain", limit + 2)]
        span: SourceSpan,
    },

    /// `include "/etc/passwd"` in a program whose includes may name only the shipped programs (the playground).
    #[error("`include \"{path}\"` reads a file, and this program may include only the shipped programs")]
    #[diagnostic(code(gridlore::check::include_not_allowed))]
    IncludeNotAllowed {
        /// The path as written.
        path: String,
        /// The quoted path.
        #[label("not read")]
        span: SourceSpan,
        /// The suggestion shown under the message.
        #[help]
        help: String,
    },

    /// `--set wall_lenn=5`: the program has no such parameter.
    #[error("unknown parameter `{name}` in `--set`")]
    #[diagnostic(code(gridlore::check::unknown_override))]
    UnknownOverride {
        /// The name given before `=` in `--set`.
        name: String,
        /// Where the name is in the rules file; `None` for a name from the command line.
        #[label("not a parameter")]
        span: Option<SourceSpan>,
        /// The suggestion shown under the message: the closest parameter, or the list of them.
        #[help]
        help: String,
    },

    /// `--set wall_len=long`, `--set w_wall=0`: a value the parameter cannot take.
    #[error("`--set {name}={value}`: {problem}")]
    #[diagnostic(code(gridlore::check::override_value))]
    OverrideValue {
        /// The parameter's name.
        name: String,
        /// The text given after `=`, as written.
        value: String,
        /// What is wrong with the value.
        problem: OverrideProblem,
        /// The parameter's declaration.
        #[label("`{name}` is declared here")]
        span: SourceSpan,
        /// The suggestion shown under the message: the parameter's type and an example value.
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
    /// `param unused: int = 3` that no rule reads.
    #[error("parameter `{name}` is never used")]
    #[diagnostic(code(gridlore::check::unused_parameter), severity(Warning), help("remove it, or use it in a rule"))]
    UnusedParameter {
        /// The parameter's name.
        name: String,
        /// The parameter's declaration.
        #[label("declared here")]
        span: SourceSpan,
    },

    /// A guard that is false at every cell: `when count(n in moore(1): fused(n) is empty) >= 9`.
    #[error("rule `{rule}` can never fire: {reason}")]
    #[diagnostic(
        code(gridlore::check::never_fires),
        severity(Warning),
        help("the guard is false at every cell, so the rule has no instances")
    )]
    NeverFires {
        /// The rule's name.
        rule: String,
        /// Why the guard is false at every cell, for the message.
        reason: String,
        /// The part of the guard that is never true (or the whole rule, if the part has no span).
        #[label("never true")]
        span: SourceSpan,
    },

    /// A body false whatever the assumed states: `then count(n in moore(1) except here: cell(n) is empty) > 100%`.
    #[error("rule `{rule}` can never hold: {reason}")]
    #[diagnostic(
        code(gridlore::check::never_holds),
        severity(Warning),
        help("the body is false whatever the assumed states, so every instance is falsified")
    )]
    NeverHolds {
        /// The rule's name.
        rule: String,
        /// Why the body is false whatever the assumed states, for the message.
        reason: String,
        /// The part of the body that is never true (or the whole rule, if the part has no span).
        #[label("never true")]
        span: SourceSpan,
    },

    /// A rule at fixed cells whose body asks them to change: `rule r weight 1 { at occupied then cell(here) is empty }`
    /// without `revise occupied`.
    #[error("rule `{rule}` can never hold at cells fused as {states}: its body asks them to change, and fixed cells keep their state")]
    #[diagnostic(code(gridlore::check::fixed_cells_never_change), severity(Warning), help("{help}"))]
    FixedNeverChange {
        /// The rule's name.
        rule: String,
        /// The fixed states (`occupied`, `empty and occupied`).
        states: String,
        /// The suggestion: which `revise` declarations would let the rule hold.
        help: String,
        /// The rule.
        #[label("false at every {states} cell")]
        span: SourceSpan,
    },
}

impl CheckWarning {
    /// The byte offset to sort by: where the first label points.
    pub fn offset(&self) -> usize {
        self.labels().and_then(|mut labels| labels.next()).map_or(0, |l| l.offset())
    }
}

/// What is wrong with a parameter value, shared by declarations and `--set`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ValueProblem {
    /// `--set wall_len=70%` for an integer parameter.
    WrongType {
        /// The parameter's type.
        expected: Type,
        /// The type of the value given.
        found: Type,
    },
    /// `--set wall_ratio=120%`.
    AboveOne,
    /// `--set wall_ratio=3/0`.
    ZeroDenominator,
    /// `--set w_wall=0`.
    NotPositive,
    /// `--set wall_len=99999999999999999999`.
    TooLarge,
    /// `--set wall_len=2` for `param wall_len: int = 5 in 3..40`.
    OutsideRange {
        /// The declared range, as `3..40`.
        range: String,
    },
}

impl fmt::Display for ValueProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ValueProblem::WrongType { expected, found } => write!(f, "expected {expected}, found {found}"),
            ValueProblem::AboveOne => f.write_str("the ratio is above 100%"),
            ValueProblem::ZeroDenominator => f.write_str("the fraction divides by zero"),
            ValueProblem::NotPositive => f.write_str("a weight must be at least 1"),
            ValueProblem::TooLarge => f.write_str("the number is too large"),
            ValueProblem::OutsideRange { range } => write!(f, "the value is outside the declared range {range}"),
        }
    }
}

/// What is wrong with the value of a `--set NAME=VALUE`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum OverrideProblem {
    /// `--set wall_len=long`: the text as given is no number.
    NotANumber(String),
    /// A number, but not one the parameter may take.
    Value(ValueProblem),
}

impl fmt::Display for OverrideProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OverrideProblem::NotANumber(text) => write!(f, "`{text}` is not a number"),
            OverrideProblem::Value(problem) => problem.fmt(f),
        }
    }
}

/// What the checker expected or found where a [`CheckError::TypeMismatch`]
/// is reported: a type of the language, or a narrower kind of thing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A type of the language, such as an integer or a pattern.
    Type(Type),
    /// A window of `placements(S)`, the only one with stencil groups.
    StencilPlacement,
    /// A window of `lines(...)`.
    LinesWindow,
    /// A window of `rects(...)`.
    RectsWindow,
    /// `horizontal`, `vertical`, `diagonal` or `antidiagonal`.
    Direction,
    /// `rotations` or `symmetries`.
    Orientations,
    /// `w.g` for a stencil group `g`.
    StencilGroup,
    /// The name of a parameter, such as `wall_len`.
    Parameter,
    /// An integer parameter or a ratio parameter.
    IntOrRatio,
    /// `cell(...)`: the state a cell is assumed to have.
    AssumedState,
    /// `fused(...)`: the state of the input map.
    FusedState,
    /// `regions(...)`: the connected components a `for each` ranges over.
    Regions,
    /// `vonneumann` or `moore`, the connectivity of regions.
    Connectivity,
    /// `3..10`, a range of line lengths.
    Range,
}

impl From<Type> for Kind {
    fn from(ty: Type) -> Kind {
        Kind::Type(ty)
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Kind::Type(ty) => ty.fmt(f),
            Kind::StencilPlacement => f.write_str("a stencil placement"),
            Kind::LinesWindow => f.write_str("a window of `lines`"),
            Kind::RectsWindow => f.write_str("a window of `rects`"),
            Kind::Direction => f.write_str("a direction"),
            Kind::Orientations => f.write_str("`rotations` or `symmetries`"),
            Kind::StencilGroup => f.write_str("a stencil group"),
            Kind::Parameter => f.write_str("a parameter"),
            Kind::IntOrRatio => f.write_str("an integer or a ratio"),
            Kind::AssumedState => f.write_str("an assumed state"),
            Kind::FusedState => f.write_str("a fused state"),
            Kind::Regions => f.write_str("`regions(...)`"),
            Kind::Connectivity => f.write_str("`vonneumann` or `moore`"),
            Kind::Range => f.write_str("a range"),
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
