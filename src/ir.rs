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
    /// Parameters in declaration order, with their final values.
    pub params: Vec<Param>,
    /// Stencils in declaration order; indexed by [`StencilId`].
    pub stencils: Vec<Stencil>,
    /// Rules in source order, the rule of each `revise` declaration among them.
    pub rules: Vec<Rule>,
    /// The `revise` declarations: which fixed states are variables.
    pub revisions: Vec<Revision>,
}

/// `revise STATE weight W`: the cells fused as `state` (empty or occupied)
/// are variables, and the rule `rules[rule]` (`at STATE then cell(here) is
/// STATE`, weight W) keeps them.
#[derive(Clone, Debug, PartialEq)]
pub struct Revision {
    /// The fixed state revised.
    pub state: crate::map::State,
    /// Index of its keeping rule in [`Program::rules`].
    pub rule: usize,
    /// The whole declaration.
    pub span: Span,
}

/// A parameter with its resolved value.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The parameter's name as declared.
    pub name: String,
    /// The value in force: the last `--set` override if any, otherwise the declared default.
    pub value: Value,
    /// The whole `param` declaration; errors about a `--set` value point here.
    pub span: Span,
    /// True when the value came from `--set` instead of the default.
    pub overridden: bool,
    /// `in LOW..HIGH`: the values the parameter may take, both ends included (what
    /// `gridlore fit` searches); `None`: any value of its type.
    pub range: Option<(Value, Value)>,
}

impl Value {
    /// `self <= other` for values of one type (`None` across types).
    pub fn at_most(self, other: Value) -> Option<bool> {
        match (self, other) {
            (Value::Int(a), Value::Int(b)) => Some(a <= b),
            (Value::Weight(a), Value::Weight(b)) => Some(a <= b),
            (Value::Ratio(a), Value::Ratio(b)) => {
                Some(u128::from(a.num) * u128::from(b.den) <= u128::from(b.num) * u128::from(a.den))
            }
            _ => None,
        }
    }
}

/// A parameter value; the variant is the parameter's type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Value {
    /// `int`: an integer ≥ 0, never negative despite the `i64`.
    Int(i64),
    /// `ratio`: an exact rational in [0, 1].
    Ratio(Ratio),
    /// `weight`: an integer ≥ 1.
    Weight(u64),
}

/// An exact non-negative rational `num / den` in lowest terms, `den > 0`.
/// Percentages are ratios: `37.5%` is 3/8.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Ratio {
    /// The numerator (at most `den` for a checked `ratio` value).
    pub num: u64,
    /// The denominator, never zero.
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
#[derive(Clone, Debug, PartialEq)]
pub enum RuleWeight {
    /// `weight W`: the weight lost by every instance whose body is false; W ≥ 1.
    Soft(u64),
    /// `hard`: every instance must hold; it carries no weight.
    Hard,
    /// `weight w * size(r)`: a weight computed per instance from the sizes of
    /// its region or windows (no counts); an instance whose weight is below 1
    /// is dropped.
    Scaled(IntExpr),
}

/// The right side of a mass test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MassBound {
    /// An exact ratio: `mass(here, empty) >= 30%`.
    Ratio(Ratio),
    /// Another mass: `mass(here, empty) > mass(here, occupied)`.
    Mass(Pos, crate::map::evidence::MassOf),
}

/// A checked rule: a template instantiated at every cell whose fused state is
/// in `scope` and where the guard holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// The rule's name, unique among the rules (`show`, `explain` and messages use it).
    pub name: String,
    /// The whole `rule` declaration.
    pub span: Span,
    /// What a falsified instance costs, or `Hard`.
    pub weight: RuleWeight,
    /// `@ LEVEL` (default 0): the weights of a higher level outrank every
    /// weight of the lower ones together (a lexicographic objective).
    pub priority: i64,
    /// Fused states of the cells the rule is instantiated at (default: uncertain).
    pub scope: StateSet,
    /// `for some w in FAMILY`: the instance exists when the guard holds for some
    /// window, and its body is the disjunction of the bodies of those windows.
    pub binder: Option<Binder>,
    /// `for each r in regions(...)`: one instance per region instead of one
    /// per cell (then `binder` is `None` and `scope` is the regions' states).
    pub each: Option<Each>,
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
    /// The window variable, of kind [`VarKind::Window`].
    pub var: VarId,
    /// The family whose windows through the instance's cell the variable ranges over.
    pub family: Family,
    /// The `for some ...` clause.
    pub span: Span,
}

/// The rule-level `for each NAME in regions(...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Each {
    /// The region variable, of kind [`VarKind::Region`].
    pub var: VarId,
    /// Which connected components are regions.
    pub regions: Regions,
    /// The `for each ...` clause.
    pub span: Span,
}

/// `regions(STATES, CONNECTIVITY, max N)`: the connected components of the
/// cells whose fused state is in `states`, of at most `max` cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Regions {
    /// The fused states of a region's cells.
    pub states: StateSet,
    /// Which neighbours connect.
    pub connectivity: Connectivity,
    /// The largest region taken; larger components have no instance.
    pub max: u32,
}

/// Which cells are neighbours in a region.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Connectivity {
    /// The four edge neighbours.
    VonNeumann,
    /// The eight edge and corner neighbours.
    Moore,
}

impl Connectivity {
    /// The neighbour offsets, edge neighbours first.
    pub fn steps(self) -> &'static [(i64, i64)] {
        const STEPS: [(i64, i64); 8] = [(0, -1), (-1, 0), (1, 0), (0, 1), (-1, -1), (1, -1), (-1, 1), (1, 1)];
        match self {
            Connectivity::VonNeumann => &STEPS[..4],
            Connectivity::Moore => &STEPS,
        }
    }

    /// The word in `regions(...)`.
    pub const fn name(self) -> &'static str {
        match self {
            Connectivity::VonNeumann => "vonneumann",
            Connectivity::Moore => "moore",
        }
    }
}

/// A variable bound by a quantifier or binder, local to one rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VarId(pub u32);

/// One variable of a rule: an entry of [`Rule::vars`].
#[derive(Clone, Debug, PartialEq)]
pub struct VarInfo {
    /// The variable's name as written, for printing and messages.
    pub name: String,
    /// Whether it stands for a cell or a window.
    pub kind: VarKind,
    /// The variable's name where it is bound.
    pub span: Span,
}

/// What a variable ranges over.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarKind {
    /// Ranges over the cells of a pattern (`count(n in moore(1): ...)`).
    Cell,
    /// Ranges over the windows of a family (`some(w in lines(5): ...)`).
    Window,
    /// Stands for one region (`for each r in regions(...)`).
    Region,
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
    /// `first(w)`: the start cell of the line window `w` (leftmost; bottom for
    /// vertical lines; bottom-left for diagonal, top-left for antidiagonal ones).
    First(VarId),
    /// `last(w)`: the other end.
    Last(VarId),
    /// `P + (dx, dy)`: a cell at an offset from another; off the grid, it has
    /// no state (`is S` is false for every S).
    Shifted {
        /// The cell moved from.
        base: Anchor,
        /// Columns to the right.
        dx: i32,
        /// Rows up.
        dy: i32,
    },
}

/// A cell a [`Pos::Shifted`] is moved from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Anchor {
    /// `here`.
    Here,
    /// A cell variable.
    Var(VarId),
    /// `first(w)`.
    First(VarId),
    /// `last(w)`.
    Last(VarId),
}

impl Pos {
    /// The cell a position is measured from, and its offset from it.
    pub fn split(self) -> (Anchor, i32, i32) {
        match self {
            Pos::Here => (Anchor::Here, 0, 0),
            Pos::Var(v) => (Anchor::Var(v), 0, 0),
            Pos::First(v) => (Anchor::First(v), 0, 0),
            Pos::Last(v) => (Anchor::Last(v), 0, 0),
            Pos::Shifted { base, dx, dy } => (base, dx, dy),
        }
    }

    /// `base + (dx, dy)`: the unshifted position when the offset is zero.
    pub fn shifted(base: Anchor, dx: i32, dy: i32) -> Pos {
        match (base, dx, dy) {
            (Anchor::Here, 0, 0) => Pos::Here,
            (Anchor::Var(v), 0, 0) => Pos::Var(v),
            (Anchor::First(v), 0, 0) => Pos::First(v),
            (Anchor::Last(v), 0, 0) => Pos::Last(v),
            _ => Pos::Shifted { base, dx, dy },
        }
    }
}

/// A Boolean expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// `true` or `false`.
    Bool(bool),
    /// `not E`, and the `not` of `is not`.
    Not(Box<Expr>),
    /// `and`: every operand holds.
    And(Vec<Expr>),
    /// `or`: some operand holds.
    Or(Vec<Expr>),
    /// `VIEW(at) is STATES`.
    Is {
        /// The map read: fused (a constant at grounding) or assumed (a variable).
        view: View,
        /// The cell tested.
        at: Pos,
        /// The accepted states (`is not` is an [`Expr::Not`] around the test).
        states: StateSet,
        /// The whole test, for warnings.
        span: Span,
    },
    /// `cell(at) is fused(of)`: the assumed state of `at` equals the fused state of `of`.
    IsFused {
        /// The cell whose assumed state is read.
        at: Pos,
        /// The cell whose fused state it must equal.
        of: Pos,
        /// The whole test.
        span: Span,
    },
    /// `mass(P, S) cmp RATIO` (`belief`, `plausibility`): the fused masses at
    /// P, quantised to 1/10000, against an exact ratio. A constant at grounding.
    Mass {
        /// The cell.
        at: Pos,
        /// What is read there.
        of: crate::map::evidence::MassOf,
        /// The comparison.
        cmp: Cmp,
        /// What it is compared with: a ratio, or a mass at another (or the same) cell.
        bound: MassBound,
        /// The whole test.
        span: Span,
    },
    /// `lhs CMP rhs` over integers: counts, sizes and constants, linear
    /// (every product has a constant side; only constants divide).
    Compare {
        /// The left side.
        lhs: IntExpr,
        /// How the sides compare.
        cmp: Cmp,
        /// The right side.
        rhs: IntExpr,
        /// The whole comparison.
        span: Span,
    },
    /// `count(var in over: cond) CMP bound`.
    Count {
        /// The cell variable, bound in `cond`.
        var: VarId,
        /// The cells counted over, clipped to the grid.
        over: Pattern,
        /// The condition counted at each cell.
        cond: Box<Expr>,
        /// How the count compares with `bound`.
        cmp: Cmp,
        /// A number of cells, or a fraction of the pattern's in-grid size.
        bound: Bound,
        /// The whole `count(...) CMP bound`, for warnings.
        span: Span,
    },
    /// `all(var in over: cond)`; true over an empty pattern.
    All {
        /// The cell variable, bound in `cond`.
        var: VarId,
        /// The cells quantified over, clipped to the grid.
        over: Pattern,
        /// The condition required at every cell.
        cond: Box<Expr>,
        /// The whole `all(...)`.
        span: Span,
    },
    /// `any(var in over: cond)`; false over an empty pattern.
    Any {
        /// The cell variable, bound in `cond`.
        var: VarId,
        /// The cells quantified over, clipped to the grid.
        over: Pattern,
        /// The condition required at some cell.
        cond: Box<Expr>,
        /// The whole `any(...)`.
        span: Span,
    },
    /// `some(var in family: cond)`: some window of the family satisfies cond.
    Some {
        /// The window variable, bound in `cond`.
        var: VarId,
        /// The family whose in-grid windows through the instance's cell are tried.
        over: Family,
        /// The condition required of some window.
        cond: Box<Expr>,
        /// The whole `some(...)`.
        span: Span,
    },
}

/// Integer arithmetic in comparisons and weights. Constant parts are folded
/// by the checker, so every product has a [`IntExpr::Const`] operand and
/// every divisor is a non-zero constant.
#[derive(Clone, Debug, PartialEq)]
pub enum IntExpr {
    /// A number.
    Const(i64),
    /// `size(v)`: the cells of the region (or window) bound to `v`.
    Size(VarId),
    /// `mass(P, S)` and its kin in a weight: the fused mass at `at` (`here`
    /// or a cell shifted from it), in units of 1/[`UNITS`](crate::map::evidence::UNITS).
    Mass {
        /// The cell.
        at: Pos,
        /// What is read there.
        of: crate::map::evidence::MassOf,
    },
    /// `count(var in over: cond)`.
    Count {
        /// The cell variable, bound in `cond`.
        var: VarId,
        /// The cells counted over, clipped to the grid.
        over: Pattern,
        /// The condition counted at each cell.
        cond: Box<Expr>,
    },
    /// `-e`.
    Neg(Box<IntExpr>),
    /// `lhs op rhs`.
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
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

impl IntOp {
    /// The operator as written.
    pub const fn symbol(self) -> &'static str {
        match self {
            IntOp::Add => "+",
            IntOp::Sub => "-",
            IntOp::Mul => "*",
            IntOp::Div => "/",
        }
    }
}

/// Comparison of a count with its bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Cmp {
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
    Rect {
        /// Width in cells (1..=101).
        w: u32,
        /// Height in cells (1..=101).
        h: u32,
        /// x offset of the bottom-left cell from the instance's cell (rightward).
        dx: i32,
        /// y offset of the bottom-left cell from the instance's cell (upward).
        dy: i32,
    },
    /// Every cell of a bound window or stencil placement.
    Window(VarId),
    /// One group of a bound stencil placement (`p.L`).
    Group(VarId, GroupId),
    /// Cells of the first pattern not in the second.
    Except(Box<Pattern>, Box<Pattern>),
    /// `P around c`: the pattern centred on the cell `c` instead of the
    /// instance's cell (`moore`, `vonneumann`, `rect` and `here` only).
    Around(Box<Pattern>, Pos),
    /// The cells of the region bound to the variable.
    Region(VarId),
    /// `border(r)`: the cells outside the region that neighbour it (in the
    /// region's connectivity), inside the grid.
    Border(VarId),
}

/// A family of windows through the instance's cell; windows reaching outside
/// the grid are not part of it.
#[derive(Clone, Debug, PartialEq)]
pub enum Family {
    /// `lines(len, dirs)`: every run of `len` consecutive cells along one of
    /// the directions that contains the cell.
    Lines {
        /// Window length in cells (1..=1000); with `longest`, the shortest length.
        len: u32,
        /// `lines(3..10)`: windows of every length from `len` to this one
        /// (equal to `len` for one length).
        longest: u32,
        /// The directions, sorted as in [`Direction::ALL`] and without repeats; all four if none is written.
        dirs: Vec<Direction>,
    },
    /// `rects(w, h)`: every `w × h` rectangle that contains the cell;
    /// `rects(w, h, rotations)` also every `h × w` one.
    Rects {
        /// Window width in cells (1..=32).
        w: u32,
        /// Window height in cells (1..=32).
        h: u32,
        /// Both orientations; never set for a square, whose turn is itself
        /// (the checker drops it so that each window is placed once).
        rotations: bool,
    },
    /// `placements(S)` / `placements(S on G)`: every translation of the stencil
    /// that puts one of its cells (of group G) on the instance's cell.
    Placements {
        /// The stencil placed.
        stencil: StencilId,
        /// The group that must have a cell on the instance's cell; `None`: any group.
        on: Option<GroupId>,
        /// As written: the stencil only, `rotations` or `symmetries` (for printing).
        orientations: Orientations,
        /// The distinct turns placed, the identity first: a turn that gives the
        /// same cells in the same groups as an earlier one is left out.
        turns: Vec<Turn>,
    },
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
    /// The four directions in their fixed order; `lines(L)` without directions uses all of them.
    pub const ALL: [Direction; 4] =
        [Direction::Horizontal, Direction::Vertical, Direction::Diagonal, Direction::AntiDiagonal];

    /// The (dx, dy) from one cell of a line to the next (x rightward, y upward).
    pub const fn step(self) -> (i32, i32) {
        match self {
            Direction::Horizontal => (1, 0),
            Direction::Vertical => (0, 1),
            Direction::Diagonal => (1, 1),
            Direction::AntiDiagonal => (1, -1),
        }
    }

    /// The word for the direction in `lines(L, ...)` and in printed programs.
    pub const fn name(self) -> &'static str {
        match self {
            Direction::Horizontal => "horizontal",
            Direction::Vertical => "vertical",
            Direction::Diagonal => "diagonal",
            Direction::AntiDiagonal => "antidiagonal",
        }
    }
}

/// A stencil: an index into [`Program::stencils`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StencilId(pub u32);

/// A group of a stencil: an index into that stencil's [`Stencil::groups`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroupId(pub u32);

/// A pattern drawn as ASCII art. Offsets are (dx, dy) from the stencil's
/// bottom-left corner, y upward (the drawing's last row is dy = 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Stencil {
    /// The stencil's name as declared.
    pub name: String,
    /// The whole `stencil` declaration.
    pub span: Span,
    /// Columns of the drawing (1..=64), `.` cells included.
    pub width: u32,
    /// Rows of the drawing (1..=64).
    pub height: u32,
    /// Groups in order of first appearance; indexed by [`GroupId`].
    pub groups: Vec<Group>,
}

/// Which orientations of a stencil `placements` puts down.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientations {
    /// The stencil as drawn.
    One,
    /// `rotations`: the four quarter turns.
    Rotations,
    /// `symmetries`: the four quarter turns of the drawing and of its mirror image.
    Symmetries,
}

/// A turn of a stencil: mirrored left to right first (when `mirror`), then
/// `quarter` quarter turns counter-clockwise; the result is shifted back into
/// its bounding box, so offsets stay non-negative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Turn {
    /// Mirror x before turning.
    pub mirror: bool,
    /// Quarter turns counter-clockwise, 0..=3.
    pub quarter: u8,
}

impl RuleWeight {
    /// The weight of one instance, 0 for a hard rule; `leaf` gives the value
    /// at the instance of each size and mass (a mass in units of 1/`UNITS`).
    /// `None` when a scaled weight is below 1: then the instance is dropped.
    pub fn of_instance(&self, leaf: impl FnMut(&IntExpr) -> i128) -> Option<u64> {
        match self {
            RuleWeight::Hard => Some(0),
            RuleWeight::Soft(w) => Some(*w),
            RuleWeight::Scaled(e) => {
                let w = e.weight_value(leaf);
                (w >= 1).then(|| u64::try_from(w).unwrap_or(u64::MAX))
            }
        }
    }
}

impl IntExpr {
    /// The value of a per-instance weight. Without masses, integer arithmetic
    /// (a division rounds toward zero). With masses, exact at the masses'
    /// resolution 1/`UNITS` (a division rounds toward zero there) and then
    /// rounded to the nearest integer, halves up: `10 * mass(here, occupied)`
    /// at m = 0.45 is 5. `leaf` gives sizes, and masses in units.
    pub fn weight_value(&self, mut leaf: impl FnMut(&IntExpr) -> i128) -> i128 {
        let units = i128::from(crate::map::evidence::UNITS);
        match self.in_units(&mut leaf) {
            (v, true) => v.saturating_add(units / 2).div_euclid(units),
            (v, false) => v,
        }
    }

    /// The value, and whether it is in units of 1/`UNITS` (it mentions a mass).
    fn in_units(&self, leaf: &mut impl FnMut(&IntExpr) -> i128) -> (i128, bool) {
        use crate::ground::eval::apply;
        let units = i128::from(crate::map::evidence::UNITS);
        let lift = |(v, u): (i128, bool), to: bool| if to && !u { v.saturating_mul(units) } else { v };
        match self {
            IntExpr::Const(c) => (i128::from(*c), false),
            IntExpr::Mass { .. } => (leaf(self), true),
            IntExpr::Size(_) | IntExpr::Count { .. } => (leaf(self), false),
            IntExpr::Neg(inner) => {
                let (v, u) = inner.in_units(leaf);
                (v.saturating_neg(), u)
            }
            IntExpr::Binary { op, lhs, rhs } => {
                let (a, b) = (lhs.in_units(leaf), rhs.in_units(leaf));
                match op {
                    IntOp::Add | IntOp::Sub => {
                        let u = a.1 || b.1;
                        (apply(*op, lift(a, u), lift(b, u)), u)
                    }
                    // The checker multiplies a varying value by a constant only;
                    // two masses would be in units squared.
                    IntOp::Mul if a.1 && b.1 => (apply(*op, a.0, b.0) / units, true),
                    IntOp::Mul => (apply(*op, a.0, b.0), a.1 || b.1),
                    // Divisors are constants, never in units.
                    IntOp::Div => (apply(*op, a.0, lift(b, false)), a.1),
                }
            }
        }
    }
}

impl Turn {
    /// The stencil as drawn.
    pub const IDENTITY: Turn = Turn { mirror: false, quarter: 0 };

    /// Where the offset `(dx, dy)` of a `w × h` drawing lands.
    pub fn apply(self, (dx, dy): (i32, i32), w: u32, h: u32) -> (i32, i32) {
        let (mut x, mut y) = (dx, dy);
        let (mut w, mut h) = (w as i32, h as i32);
        if self.mirror {
            x = w - 1 - x;
        }
        for _ in 0..self.quarter {
            // (x, y) in a w × h box → (h − 1 − y, x) in an h × w box.
            (x, y) = (h - 1 - y, x);
            std::mem::swap(&mut w, &mut h);
        }
        (x, y)
    }
}

impl Stencil {
    /// The cells of group `g` turned by `t`, sorted by (dy, dx).
    pub fn turned_cells(&self, g: GroupId, t: Turn) -> Vec<(i32, i32)> {
        let mut cells: Vec<(i32, i32)> =
            self.groups[g.0 as usize].cells.iter().map(|&c| t.apply(c, self.width, self.height)).collect();
        cells.sort_unstable_by_key(|&(dx, dy)| (dy, dx));
        cells
    }

    /// The distinct turns of `orientations`, the identity first, each kept
    /// only when its groups' cells differ from every earlier turn's.
    pub fn turns(&self, orientations: Orientations) -> Vec<Turn> {
        let candidates: Vec<Turn> = match orientations {
            Orientations::One => vec![Turn::IDENTITY],
            Orientations::Rotations => (0..4).map(|quarter| Turn { mirror: false, quarter }).collect(),
            Orientations::Symmetries => [false, true]
                .into_iter()
                .flat_map(|mirror| (0..4).map(move |quarter| Turn { mirror, quarter }))
                .collect(),
        };
        let mut seen: Vec<Vec<Vec<(i32, i32)>>> = Vec::new();
        let mut turns = Vec::new();
        for t in candidates {
            let cells: Vec<Vec<(i32, i32)>> =
                (0..self.groups.len()).map(|g| self.turned_cells(GroupId(g as u32), t)).collect();
            if !seen.contains(&cells) {
                seen.push(cells);
                turns.push(t);
            }
        }
        turns
    }
}

/// The cells of a stencil marked with one character.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// The character that marks the group's cells in the drawing.
    pub name: char,
    /// Cell offsets, sorted by (dy, dx).
    pub cells: Vec<(i32, i32)>,
}

impl Program {
    /// The parameter called `name`, with its final value.
    pub fn param(&self, name: &str) -> Option<&Param> {
        self.params.iter().find(|p| p.name == name)
    }

    /// The fused states whose cells are variables: the uncertain ones and every revised state.
    pub fn variable_states(&self) -> crate::map::StateSet {
        self.revisions
            .iter()
            .fold(crate::map::StateSet::UNCERTAIN, |set, r| set.union(crate::map::StateSet::single(r.state)))
    }

    /// The `revise` declaration whose keeping rule is `rules[rule]`.
    pub fn revision_of(&self, rule: usize) -> Option<&Revision> {
        self.revisions.iter().find(|r| r.rule == rule)
    }

    /// The rule called `name`; rule names are unique.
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
