//! The syntax tree of a `.rules` program, as written: names are unresolved
//! strings, numbers are literals, every node carries its [`Span`].
//! The checker turns it into [`crate::ir`].

use crate::diag::{Span, Spanned};

/// A name as written, with its span.
pub type Ident = Spanned<String>;

/// A parsed program: its declarations in source order.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    /// Parameters, stencils and rules in source order; the checker declares all parameters and
    /// stencils before checking any rule, so a use may precede its declaration.
    pub items: Vec<Item>,
}

/// One top-level declaration.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// `param NAME: TYPE = VALUE`.
    Param(Param),
    /// `stencil NAME { ... }`.
    Stencil(Stencil),
    /// `rule NAME (weight W | hard) { ... }`, boxed.
    Rule(Box<Rule>),
    /// `include "PATH"` or `include office`; the loader replaces it by the included declarations.
    Include(Include),
    /// `override param NAME = VALUE`.
    Override(Override),
    /// `revise STATE weight W`, as the rule `revise_STATE` that keeps the fused
    /// state at cells fused as STATE (`at STATE then cell(here) is STATE`).
    Revise(Box<Rule>),
}

/// `include "PATH"` or `include NAME`.
#[derive(Clone, Debug, PartialEq)]
pub struct Include {
    /// What is included.
    pub target: IncludeTarget,
    /// The whole declaration.
    pub span: Span,
}

/// What an `include` names.
#[derive(Clone, Debug, PartialEq)]
pub enum IncludeTarget {
    /// A file, relative to the including file; the span covers the quoted text.
    Path(Spanned<String>),
    /// A built-in program: `office`, `furniture`, `roads` or `baseline`.
    Builtin(Ident),
}

/// `override param NAME = VALUE`: a new default for a parameter declared
/// (usually in an included file) before or after it; `--set` still wins.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The parameter.
    pub name: Ident,
    /// Its new default.
    pub value: Literal,
    /// `in LOW..HIGH`: a new range replacing the declared one, with its span.
    pub range: Option<(Literal, Literal, Span)>,
    /// The whole declaration.
    pub span: Span,
}

/// `param NAME: TYPE = VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The parameter's name; parameters and stencils share one namespace.
    pub name: Ident,
    /// The type name as written (`int`, `ratio`, `weight`; checked later).
    pub ty: Ident,
    /// The default value after `=`; a `--set NAME=VALUE` override replaces it in the checker.
    pub value: Literal,
    /// `in LOW..HIGH`: the values the parameter may take, and the span of the whole range.
    pub range: Option<(Literal, Literal, Span)>,
    /// The whole declaration, from `param` to the value (or range).
    pub span: Span,
}

/// A number literal.
pub type Literal = Spanned<LiteralKind>;

/// What a number literal says, before it is checked against a parameter type or position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LiteralKind {
    /// `5`.
    Int(u64),
    /// `37.5%`, `3/8` or `0.7`, as the unreduced fraction `num / den`
    /// (`37.5%` is 375/1000; the denominator may be zero in `3/0`).
    Ratio {
        /// The digits without the point (`375` for `37.5%`), or the `N` of `N/D`.
        num: u64,
        /// 10^k for k digits after the point (times 100 for a percentage), or the `D` of `N/D`.
        den: u64,
        /// How it was written, so that messages can quote it back.
        form: RatioForm,
    },
}

impl std::fmt::Display for LiteralKind {
    /// The literal as written (up to leading zeros).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            LiteralKind::Int(n) => write!(f, "{n}"),
            LiteralKind::Ratio { num, den, form } => match form {
                RatioForm::Fraction => write!(f, "{num}/{den}"),
                RatioForm::Decimal => write_decimal(f, num, den),
                RatioForm::Percent => {
                    write_decimal(f, num, den / 100)?;
                    f.write_str("%")
                }
            },
        }
    }
}

/// `num / den` with `den` a power of ten, as a decimal number.
fn write_decimal(f: &mut std::fmt::Formatter<'_>, num: u64, den: u64) -> std::fmt::Result {
    let places = den.max(1).ilog10() as usize;
    if places == 0 {
        return write!(f, "{num}");
    }
    let digits = format!("{num:0>width$}", width = places + 1);
    let (whole, frac) = digits.split_at(digits.len() - places);
    write!(f, "{whole}.{frac}")
}

/// How a ratio literal was written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RatioForm {
    /// `37.5%`: `den` is a power of ten times 100.
    Percent,
    /// `3/8`: numerator and denominator as written.
    Fraction,
    /// `0.7`: `den` is a power of ten.
    Decimal,
}

/// A literal or a parameter name, where either may stand.
#[derive(Clone, Debug, PartialEq)]
pub enum Operand {
    /// A number written in place (`weight 10`, `>= 75%`).
    Literal(Literal),
    /// A parameter name, resolved by the checker (`weight w_wall`, `>= wall_ratio`).
    Name(Ident),
    /// Integer arithmetic with an operator, as a count bound (`>= k - 1`).
    Expr(IntExpr),
}

impl Operand {
    /// The span of the literal or the name, for messages about the operand.
    pub fn span(&self) -> Span {
        match self {
            Operand::Literal(l) => l.span,
            Operand::Name(n) => n.span,
            Operand::Expr(e) => e.span,
        }
    }
}

/// `stencil NAME { "row" ... }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Stencil {
    /// The stencil's name, used in `placements(NAME)`; shares one namespace with parameters.
    pub name: Ident,
    /// The rows top-down, without quotes; each span covers the row's text.
    pub rows: Vec<Spanned<String>>,
    /// The whole declaration, from `stencil` to the closing `}`.
    pub span: Span,
}

/// `rule NAME (weight W | hard) { [at S] [for some x in F] [when E] then E }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// The rule's name; rule names have their own namespace and must be unique.
    pub name: Ident,
    /// `weight W` or `hard`, spanning that part of the header.
    pub weight: Spanned<Weight>,
    /// `at STATES`: the fused states of the cells the rule applies at; `None` means `uncertain`.
    pub at: Option<States>,
    /// `for some NAME in FAMILY`, if written.
    pub binder: Option<Binder>,
    /// `when EXPR`, which may read only the fused map; `None` means `true`.
    pub guard: Option<Expr>,
    /// `then EXPR`: what the assumed map should satisfy at each instance.
    pub body: Expr,
    /// The whole declaration, from `rule` to the closing `}`.
    pub span: Span,
}

/// A rule's `weight W` or `hard`.
#[derive(Clone, Debug, PartialEq)]
pub enum Weight {
    /// `hard`: every instance must hold.
    Hard,
    /// `weight W [@ LEVEL]`: an integer literal, a parameter name or arithmetic, which the checker
    /// requires to be positive; `LEVEL` (default 0) is the priority level.
    Soft(Operand, Option<IntExpr>),
}

/// A state word (`empty`, `uncertain`, `any`, ...) or an explicit set.
pub type States = Spanned<StatesKind>;

/// How a state set was written.
#[derive(Clone, Debug, PartialEq)]
pub enum StatesKind {
    /// One word: a state (`empty`, `occupied`, `unknown`, `conflict`) or a named set (`uncertain`, `fixed`, `any`).
    Word(Ident),
    /// `{W, W, ...}`: the union of the listed words, which may themselves name sets.
    Set(Vec<Ident>),
}

/// `for some NAME in FAMILY` or `for each NAME in regions(...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Binder {
    /// `for each` (one instance per region) rather than `for some`.
    pub each: bool,
    /// The window or region variable, visible in the guard and the body.
    pub var: Ident,
    /// The family after `in`; the checker rejects a pattern here.
    pub domain: Domain,
    /// The whole `for some ...` clause.
    pub span: Span,
}

/// A Boolean expression with its span.
pub type Expr = Spanned<ExprKind>;

/// An expression node of a guard or body.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// `true` or `false`.
    Bool(bool),
    /// `not E`; the `not` of `is not` is kept in `Is { negated, .. }` instead.
    Not(Box<Expr>),
    /// `A and B and ...`: two or more operands (a single operand stands for itself).
    And(Vec<Expr>),
    /// `A or B or ...`: two or more operands (a single operand stands for itself).
    Or(Vec<Expr>),
    /// `VIEW is [not] RHS`.
    Is {
        /// The view left of `is`.
        view: View,
        /// Whether `is not` was written.
        negated: bool,
        /// A state set, or the `fused(Q)` of `cell(P) is fused(Q)`.
        rhs: IsRhs,
    },
    /// `SUM cmp SUM` or `count(...) cmp RATIO`: `count(n in moore(1): E) >= 6`.
    Compare {
        /// The left side: integer arithmetic over counts, sizes, numbers and parameters.
        lhs: Box<IntExpr>,
        /// The comparison operator, with its span.
        cmp: Spanned<CmpOp>,
        /// The right side.
        rhs: Box<CompareRhs>,
    },
    /// `mass(P, S) cmp RATIO` (also `belief`, `plausibility`): a fused cell's masses against a
    /// ratio or another mass.
    Mass {
        /// The mass on the left.
        lhs: MassRef,
        /// The comparison operator.
        cmp: Spanned<CmpOp>,
        /// A ratio literal, a `ratio` parameter's name, or another mass.
        rhs: MassRhs,
    },
    /// `all/any/some(var in domain: cond)`.
    Quantified {
        /// `all`, `any` or `some`, with the keyword's span.
        quantifier: Spanned<Quantifier>,
        /// The bound variable: a cell for `all` and `any`, a window for `some`; visible in `cond` only.
        var: Ident,
        /// A pattern for `all` and `any`, a family for `some`; the checker tells them apart.
        domain: Domain,
        /// The condition tested for each cell or window.
        cond: Box<Expr>,
    },
}

/// `mass(P, S)`, `belief(P, S)` or `plausibility(P, S)` as written.
#[derive(Clone, Debug, PartialEq)]
pub struct MassRef {
    /// `mass`, `belief` or `plausibility`, with the word's span.
    pub kind: Spanned<MassKind>,
    /// The cell.
    pub at: Position,
    /// The state word (checked later).
    pub state: Ident,
}

/// The right side of a mass test.
#[derive(Clone, Debug, PartialEq)]
pub enum MassRhs {
    /// A ratio literal or a `ratio` parameter's name.
    Bound(Operand),
    /// Another mass.
    Mass(MassRef),
}

/// Which function of a cell's masses a mass test reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MassKind {
    /// `mass(P, S)`: the mass on S itself.
    Mass,
    /// `belief(P, S)`: the mass committed to S.
    Belief,
    /// `plausibility(P, S)`: the mass that does not exclude S.
    Plausibility,
}

impl MassKind {
    /// The word as written.
    pub const fn name(self) -> &'static str {
        match self {
            MassKind::Mass => "mass",
            MassKind::Belief => "belief",
            MassKind::Plausibility => "plausibility",
        }
    }
}

/// The right side of a comparison.
#[derive(Clone, Debug, PartialEq)]
pub enum CompareRhs {
    /// A ratio literal (`75%`, `3/8`, `0.7`): a fraction of the cells of the one count on the left.
    Ratio(Literal),
    /// Integer arithmetic, as on the left (a lone name may be a `ratio` parameter).
    Sum(IntExpr),
}

/// What stands right of `is`.
#[derive(Clone, Debug, PartialEq)]
pub enum IsRhs {
    /// `VIEW is STATES`.
    States(States),
    /// `fused(Q)`, as in `cell(P) is fused(Q)`; any other pair of views is a check error.
    View(View),
}

/// `fused(P)` or `cell(P)`.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    /// `fused` or `cell`.
    pub kind: ViewKind,
    /// The cell read: `here` or a cell variable.
    pub at: Position,
    /// From the keyword to the closing `)`.
    pub span: Span,
}

/// Which map a view reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewKind {
    /// `fused(P)`: the input map Y.
    Fused,
    /// `cell(P)`: the assumed (output) map.
    Cell,
}

/// `here` or a variable name.
pub type Position = Spanned<PositionKind>;

/// What stands inside the parentheses of a view.
#[derive(Clone, Debug, PartialEq)]
pub enum PositionKind {
    /// `here`: the instance's cell.
    Here,
    /// A variable name, which the checker resolves to a cell variable.
    Name(String),
    /// `first(w)` (`last` false) or `last(w)`: an end of the line window `w`.
    End {
        /// `last(w)` rather than `first(w)`.
        last: bool,
        /// The window variable.
        window: String,
    },
    /// `P + (dx, dy)`: the cell at an offset from another.
    Shifted {
        /// The cell moved from (never itself shifted: the parser adds up chained offsets).
        base: Box<Position>,
        /// The offsets as written, in order (`here + (1, 0) + (0, 2)` has two).
        offsets: Vec<(Offset, Offset)>,
    },
}

/// The comparison operator of a `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    /// `>=`.
    Ge,
    /// `>`.
    Gt,
    /// `<=`.
    Le,
    /// `<`.
    Lt,
    /// `==`.
    Eq,
    /// `!=`.
    Ne,
}

/// The keyword of a quantified expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantifier {
    /// `all(n in PATTERN: E)`: E holds at every cell.
    All,
    /// `any(n in PATTERN: E)`: E holds at some cell.
    Any,
    /// `some(w in FAMILY: E)`: E holds for some window.
    Some,
}

/// A pattern or family, before the checker tells which.
pub type Domain = Spanned<DomainKind>;

/// What may stand after `in`.
#[derive(Clone, Debug, PartialEq)]
pub enum DomainKind {
    /// `here`: the instance's cell, as a one-cell pattern.
    Here,
    /// A bound variable (or, mistakenly, a parameter or stencil).
    Name(Ident),
    /// `p.L`.
    Group {
        /// The placement variable `p`, which must be bound over `placements(...)`.
        var: Ident,
        /// The group character `L` as written; the checker requires one character of the stencil.
        group: Ident,
    },
    /// `name(args) [at (dx, dy)]`.
    Shape {
        /// `moore`, `vonneumann`, `rect`, `lines`, `rects` or `placements`; resolved by the checker.
        name: Ident,
        /// The arguments in the parentheses, in order.
        args: Vec<Arg>,
        /// `at (dx, dy)`; the checker allows it after `rect(...)` only.
        shift: Option<Shift>,
        /// `around P`: the pattern centred on the cell P.
        around: Option<Box<Position>>,
    },
    /// `A except B`: the cells of A not in B; a chain groups to the left.
    Except(Box<Domain>, Box<Domain>),
}

/// An argument of a shape.
pub type Arg = Spanned<ArgKind>;

/// What an argument of a shape can be.
#[derive(Clone, Debug, PartialEq)]
pub enum ArgKind {
    /// An integer literal: a radius, side or length.
    Int(u64),
    /// A name: an `int` parameter, a direction (`horizontal`, ...) or a stencil (`placements(S)`).
    Name(Ident),
    /// Integer arithmetic with at least one operator: `len - 1`, `2 * k`.
    Expr(IntExpr),
    /// `S on L`.
    On {
        /// The stencil `S`.
        stencil: Ident,
        /// The group character `L`.
        group: Ident,
    },
    /// `max N`: the size limit of `regions(...)`.
    Max(IntExpr),
    /// `A..B`: the lengths of `lines(...)` from A to B.
    Range(IntExpr, IntExpr),
    /// `{unknown, conflict}`: the states of `regions(...)`.
    States(States),
}

/// `at (dx, dy)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Shift {
    /// The offset along x (rightward).
    pub dx: Offset,
    /// The offset along y (upward).
    pub dy: Offset,
    /// The whole `at (dx, dy)`.
    pub span: Span,
}

/// One coordinate of a shift, with its span.
pub type Offset = Spanned<OffsetKind>;

/// How an offset was written.
#[derive(Clone, Debug, PartialEq)]
pub enum OffsetKind {
    /// A signed integer literal such as `-2`.
    Int(i64),
    /// An `int` parameter, so never negative.
    Name(Ident),
    /// Integer arithmetic: `-(half + 1)`, `w - 1`.
    Expr(IntExpr),
}

/// Integer arithmetic with its span.
pub type IntExpr = Spanned<IntExprKind>;

/// A node of integer arithmetic on literals and `int` parameters (and, in
/// comparisons and weights, on counts and sizes).
#[derive(Clone, Debug, PartialEq)]
pub enum IntExprKind {
    /// A whole number.
    Int(u64),
    /// An `int` parameter.
    Name(Ident),
    /// `count(var in domain: cond)`, only in comparisons.
    Count {
        /// The cell variable, visible in `cond` only.
        var: Ident,
        /// The pattern counted over; the checker rejects a family.
        domain: Box<Domain>,
        /// The condition tested at each cell of the pattern.
        cond: Box<Expr>,
    },
    /// `size(r)`: the cells of a region or window variable, only in comparisons and weights.
    Size(Ident),
    /// `mass(P, S)`, `belief(P, S)`, `plausibility(P, S)`: a fused mass, only in weights.
    Mass(Box<MassRef>),
    /// `-E`.
    Neg(Box<IntExpr>),
    /// `A op B`.
    Binary {
        /// Which operation.
        op: IntOp,
        /// The left operand.
        lhs: Box<IntExpr>,
        /// The right operand.
        rhs: Box<IntExpr>,
    },
}

/// An operation of integer arithmetic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IntOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/`, rounding toward zero.
    Div,
}
