//! The syntax tree of a `.rules` program, as written: names are unresolved
//! strings, numbers are literals, every node carries its [`Span`].
//! The checker turns it into [`crate::ir`].

use crate::diag::{Span, Spanned};

/// A name as written, with its span.
pub type Ident = Spanned<String>;

/// A parsed program: its declarations in source order.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    pub items: Vec<Item>,
}

/// One top-level declaration.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    Param(Param),
    Stencil(Stencil),
    Rule(Box<Rule>),
}

/// `param NAME: TYPE = VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: Ident,
    /// The type name as written (`int`, `ratio`, `weight`; checked later).
    pub ty: Ident,
    pub value: Literal,
    pub span: Span,
}

/// A number literal.
pub type Literal = Spanned<LiteralKind>;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LiteralKind {
    /// `5`.
    Int(u64),
    /// `37.5%`, `3/8` or `0.7`, as the unreduced fraction `num / den`
    /// (`37.5%` is 375/1000; the denominator may be zero in `3/0`).
    Ratio { num: u64, den: u64, form: RatioForm },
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
    Percent,
    Fraction,
    Decimal,
}

/// A literal or a parameter name, where either may stand.
#[derive(Clone, Debug, PartialEq)]
pub enum Operand {
    Literal(Literal),
    Name(Ident),
}

impl Operand {
    pub fn span(&self) -> Span {
        match self {
            Operand::Literal(l) => l.span,
            Operand::Name(n) => n.span,
        }
    }
}

/// `stencil NAME { "row" ... }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Stencil {
    pub name: Ident,
    /// The rows top-down, without quotes; each span covers the row's text.
    pub rows: Vec<Spanned<String>>,
    pub span: Span,
}

/// `rule NAME (weight W | hard) { [at S] [for some x in F] [when E] then E }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub name: Ident,
    pub weight: Spanned<Weight>,
    pub at: Option<States>,
    pub binder: Option<Binder>,
    pub guard: Option<Expr>,
    pub body: Expr,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Weight {
    Hard,
    Soft(Operand),
}

/// A state word (`empty`, `uncertain`, `any`, ...) or an explicit set.
pub type States = Spanned<StatesKind>;

#[derive(Clone, Debug, PartialEq)]
pub enum StatesKind {
    Word(Ident),
    Set(Vec<Ident>),
}

/// `for some NAME in FAMILY`.
#[derive(Clone, Debug, PartialEq)]
pub struct Binder {
    pub var: Ident,
    pub domain: Domain,
    pub span: Span,
}

pub type Expr = Spanned<ExprKind>;

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    Bool(bool),
    Not(Box<Expr>),
    And(Vec<Expr>),
    Or(Vec<Expr>),
    /// `VIEW is [not] RHS`.
    Is {
        view: View,
        negated: bool,
        rhs: IsRhs,
    },
    /// `count(var in domain: cond) cmp bound`.
    Count {
        var: Ident,
        domain: Domain,
        cond: Box<Expr>,
        cmp: Spanned<CmpOp>,
        bound: Operand,
    },
    /// `all/any/some(var in domain: cond)`.
    Quantified {
        quantifier: Spanned<Quantifier>,
        var: Ident,
        domain: Domain,
        cond: Box<Expr>,
    },
}

/// What stands right of `is`.
#[derive(Clone, Debug, PartialEq)]
pub enum IsRhs {
    States(States),
    View(View),
}

/// `fused(P)` or `cell(P)`.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    pub kind: ViewKind,
    pub at: Position,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewKind {
    Fused,
    Cell,
}

/// `here` or a variable name.
pub type Position = Spanned<PositionKind>;

#[derive(Clone, Debug, PartialEq)]
pub enum PositionKind {
    Here,
    Name(String),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    Ge,
    Gt,
    Le,
    Lt,
    Eq,
    Ne,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantifier {
    All,
    Any,
    Some,
}

/// A pattern or family, before the checker tells which.
pub type Domain = Spanned<DomainKind>;

#[derive(Clone, Debug, PartialEq)]
pub enum DomainKind {
    Here,
    /// A bound variable (or, mistakenly, a parameter or stencil).
    Name(Ident),
    /// `p.L`.
    Group {
        var: Ident,
        group: Ident,
    },
    /// `name(args) [at (dx, dy)]`.
    Shape {
        name: Ident,
        args: Vec<Arg>,
        shift: Option<Shift>,
    },
    Except(Box<Domain>, Box<Domain>),
}

/// An argument of a shape.
pub type Arg = Spanned<ArgKind>;

#[derive(Clone, Debug, PartialEq)]
pub enum ArgKind {
    Int(u64),
    Name(Ident),
    /// `S on L`.
    On {
        stencil: Ident,
        group: Ident,
    },
}

/// `at (dx, dy)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Shift {
    pub dx: Offset,
    pub dy: Offset,
    pub span: Span,
}

pub type Offset = Spanned<OffsetKind>;

#[derive(Clone, Debug, PartialEq)]
pub enum OffsetKind {
    Int(i64),
    Name(Ident),
}
