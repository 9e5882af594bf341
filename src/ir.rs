//! The checked rule program: the typed IR that grounding consumes.
//!
//! Everything here has passed the checker: parameters are resolved to values
//! (including `--set` overrides), names are resolved to indices, guards read
//! only the fused map, weights are positive. Grounding is total on this IR.

use crate::diag::Span;
use crate::map::StateSet;

/// A checked `.rules` program.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    pub params: Vec<Param>,
    pub stencils: Vec<Stencil>,
    pub rules: Vec<Rule>,
}

/// A parameter with its resolved value.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    pub value: Value,
    pub span: Span,
    /// True when the value came from `--set` instead of the default.
    pub overridden: bool,
}

/// A parameter value; the variant is the parameter's type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Value {
    Int(i64),
    Ratio(Ratio),
    Weight(u64),
}

/// An exact non-negative rational `num / den` in lowest terms, `den > 0`.
/// Percentages are ratios: `37.5%` is 3/8.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Ratio {
    pub num: u64,
    pub den: u64,
}

impl Ratio {
    /// `num / den` in lowest terms; `None` when `den` is zero.
    pub fn new(num: u64, den: u64) -> Option<Ratio> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den);
        Some(Ratio { num: num / g, den: den / g })
    }

    /// ⌈self · k⌉, exactly (in u128: `num · k` may pass u64; a result past
    /// u64, possible only for ratios above 1, saturates).
    pub fn ceil_of(self, k: u64) -> u64 {
        let exact = (self.num as u128 * k as u128).div_ceil(self.den as u128);
        u64::try_from(exact).unwrap_or(u64::MAX)
    }

    /// ⌊self · k⌋, exactly (in u128, as [`Ratio::ceil_of`]).
    pub fn floor_of(self, k: u64) -> u64 {
        let exact = self.num as u128 * k as u128 / self.den as u128;
        u64::try_from(exact).unwrap_or(u64::MAX)
    }
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a.max(1)
    } else {
        gcd(b, a % b)
    }
}

/// A soft rule's weight, or a hard rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RuleWeight {
    Soft(u64),
    Hard,
}

/// A checked rule: a template instantiated at every cell whose fused state is
/// in `scope` and where the guard holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub name: String,
    pub span: Span,
    pub weight: RuleWeight,
    /// Fused states of the cells the rule is instantiated at (default: uncertain).
    pub scope: StateSet,
    /// `for some w in FAMILY`: the instance exists when the guard holds for some
    /// window, and its body is the disjunction of the bodies of those windows.
    pub binder: Option<Binder>,
    /// A condition over the fused map only (may mention the binder's window).
    pub guard: Expr,
    /// The condition over assumed states that the instance asks for.
    pub body: Expr,
    /// The variables bound in this rule, indexed by [`VarId`].
    pub vars: Vec<VarInfo>,
}

/// The rule-level `for some NAME in FAMILY`.
#[derive(Clone, Debug, PartialEq)]
pub struct Binder {
    pub var: VarId,
    pub family: Family,
    pub span: Span,
}

/// A variable bound by a quantifier or binder, local to one rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VarId(pub u32);

#[derive(Clone, Debug, PartialEq)]
pub struct VarInfo {
    pub name: String,
    pub kind: VarKind,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarKind {
    /// Ranges over the cells of a pattern (`count(n in moore(1): ...)`).
    Cell,
    /// Ranges over the windows of a family (`some(w in lines(5): ...)`).
    Window,
}

/// Which view of a cell an expression reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    /// `fused(p)`: the input map Y, a constant.
    Fused,
    /// `cell(p)`: the assumed (output) state, a variable.
    Assumed,
}

/// A cell position an expression refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pos {
    /// The cell the rule is instantiated at.
    Here,
    /// A cell variable bound by `count`, `all` or `any`.
    Var(VarId),
}

/// A Boolean expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Bool(bool),
    Not(Box<Expr>),
    And(Vec<Expr>),
    Or(Vec<Expr>),
    /// `VIEW(at) is STATES`.
    Is {
        view: View,
        at: Pos,
        states: StateSet,
        span: Span,
    },
    /// `cell(at) is fused(of)`: the assumed state of `at` equals the fused state of `of`.
    IsFused {
        at: Pos,
        of: Pos,
        span: Span,
    },
    /// `count(var in over: cond) CMP bound`.
    Count {
        var: VarId,
        over: Pattern,
        cond: Box<Expr>,
        cmp: Cmp,
        bound: Bound,
        span: Span,
    },
    /// `all(var in over: cond)`; true over an empty pattern.
    All {
        var: VarId,
        over: Pattern,
        cond: Box<Expr>,
        span: Span,
    },
    /// `any(var in over: cond)`; false over an empty pattern.
    Any {
        var: VarId,
        over: Pattern,
        cond: Box<Expr>,
        span: Span,
    },
    /// `some(var in family: cond)`: some window of the family satisfies cond.
    Some {
        var: VarId,
        over: Family,
        cond: Box<Expr>,
        span: Span,
    },
}

/// Comparison of a count with its bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Cmp {
    Ge,
    Gt,
    Le,
    Lt,
    Eq,
    Ne,
}

/// The right-hand side of a count comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// An absolute number of cells.
    Count(u64),
    /// A fraction of the pattern's size at the instance (cells inside the grid),
    /// compared exactly: `count >= 75%` over k cells means count ≥ ⌈3k/4⌉.
    Fraction(Ratio),
}

/// A set of cells relative to the instance's cell, clipped to the grid.
#[derive(Clone, Debug, PartialEq)]
pub enum Pattern {
    /// Just the cell itself.
    Here,
    /// Cells at Chebyshev distance 1..=r (the centre excluded).
    Moore(u32),
    /// Cells at Manhattan distance 1..=r (the centre excluded).
    VonNeumann(u32),
    /// A `w × h` rectangle whose bottom-left cell is at offset (dx, dy);
    /// `rect(w, h)` centred on the cell has dx = -(w-1)/2, dy = -(h-1)/2.
    Rect { w: u32, h: u32, dx: i32, dy: i32 },
    /// Every cell of a bound window or stencil placement.
    Window(VarId),
    /// One group of a bound stencil placement (`p.L`).
    Group(VarId, GroupId),
    /// Cells of the first pattern not in the second.
    Except(Box<Pattern>, Box<Pattern>),
}

/// A family of windows through the instance's cell; windows reaching outside
/// the grid are not part of it.
#[derive(Clone, Debug, PartialEq)]
pub enum Family {
    /// `lines(len, dirs)`: every run of `len` consecutive cells along one of
    /// the directions that contains the cell.
    Lines { len: u32, dirs: Vec<Direction> },
    /// `rects(w, h)`: every `w × h` rectangle that contains the cell.
    Rects { w: u32, h: u32 },
    /// `placements(S)` / `placements(S on G)`: every translation of the stencil
    /// that puts one of its cells (of group G) on the instance's cell.
    Placements { stencil: StencilId, on: Option<GroupId> },
}

/// A line direction, in this order everywhere (grounding enumerates windows in it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Direction {
    /// Along x: step (1, 0).
    Horizontal,
    /// Along y: step (0, 1).
    Vertical,
    /// Step (1, 1).
    Diagonal,
    /// Step (1, -1).
    AntiDiagonal,
}

impl Direction {
    pub const ALL: [Direction; 4] =
        [Direction::Horizontal, Direction::Vertical, Direction::Diagonal, Direction::AntiDiagonal];

    pub const fn step(self) -> (i32, i32) {
        match self {
            Direction::Horizontal => (1, 0),
            Direction::Vertical => (0, 1),
            Direction::Diagonal => (1, 1),
            Direction::AntiDiagonal => (1, -1),
        }
    }

    pub const fn name(self) -> &'static str {
        match self {
            Direction::Horizontal => "horizontal",
            Direction::Vertical => "vertical",
            Direction::Diagonal => "diagonal",
            Direction::AntiDiagonal => "antidiagonal",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StencilId(pub u32);

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroupId(pub u32);

/// A pattern drawn as ASCII art. Offsets are (dx, dy) from the stencil's
/// bottom-left corner, y upward (the drawing's last row is dy = 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Stencil {
    pub name: String,
    pub span: Span,
    pub width: u32,
    pub height: u32,
    /// Groups in order of first appearance; indexed by [`GroupId`].
    pub groups: Vec<Group>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// The character that marks the group's cells in the drawing.
    pub name: char,
    /// Cell offsets, sorted by (dy, dx).
    pub cells: Vec<(i32, i32)>,
}

impl Program {
    pub fn param(&self, name: &str) -> Option<&Param> {
        self.params.iter().find(|p| p.name == name)
    }

    pub fn rule(&self, name: &str) -> Option<&Rule> {
        self.rules.iter().find(|r| r.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratios_round_exactly() {
        let seventy = Ratio::new(70, 100).expect("ratio");
        assert_eq!(seventy, Ratio { num: 7, den: 10 });
        assert_eq!(seventy.ceil_of(10), 7);
        assert_eq!(seventy.ceil_of(4), 3);
        let three_eighths = Ratio::new(375, 1000).expect("ratio");
        assert_eq!(three_eighths.ceil_of(8), 3);
        assert_eq!(three_eighths.ceil_of(5), 2);
        assert_eq!(Ratio::new(3, 4).expect("ratio").ceil_of(5), 4);
        // An 18-digit ratio times a window length: the product passes u64, the result does not.
        let fine = Ratio::new(999_999_999_999_999_999, 1_000_000_000_000_000_000).expect("ratio");
        assert_eq!(fine.ceil_of(23), 23);
        assert_eq!(fine.floor_of(23), 22);
        assert_eq!(Ratio::new(u64::MAX, 1).expect("ratio").ceil_of(3), u64::MAX);
    }
}
