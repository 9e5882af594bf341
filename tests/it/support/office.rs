//! The paper's four rules stated directly from SEMANTICS §4, plus the IR they
//! should check to, written by hand.

use gridlore::diag::Span;
use gridlore::ir::*;
use gridlore::map::{CategoricalMap, Cell, State, StateSet};

#[derive(Clone, Copy, Debug)]
pub struct OfficeParams {
    pub w_default: u64,
    pub w_empty: u64,
    pub w_wall: u64,
    pub w_unexplored: u64,
    pub wall_len: u32,
    /// wall_ratio as num/den
    pub wall_ratio: (u64, u64),
}

impl Default for OfficeParams {
    fn default() -> Self {
        OfficeParams { w_default: 1, w_empty: 5, w_wall: 10, w_unexplored: 100, wall_len: 5, wall_ratio: (7, 10) }
    }
}

fn ceil_div(a: u64, b: u64) -> u64 {
    a.div_ceil(b)
}

fn neighbours(map: &CategoricalMap, c: Cell) -> Vec<Cell> {
    let mut out = Vec::new();
    for dy in -1i64..=1 {
        for dx in -1i64..=1 {
            let (x, y) = (c.x as i64 + dx, c.y as i64 + dy);
            if (dx, dy) != (0, 0) && map.contains(x, y) {
                out.push(Cell::new(x as u32, y as u32));
            }
        }
    }
    out
}

/// The windows of `len` cells through `c` in the four directions, fully inside the map.
fn windows(map: &CategoricalMap, c: Cell, len: u32) -> Vec<Vec<Cell>> {
    let mut out = Vec::new();
    for (sx, sy) in [(1i64, 0i64), (0, 1), (1, 1), (1, -1)] {
        for start in 0..len as i64 {
            let cells: Vec<Cell> = (0..len as i64)
                .map(|i| (c.x as i64 + (i - start) * sx, c.y as i64 + (i - start) * sy))
                .filter(|(x, y)| map.contains(*x, *y))
                .map(|(x, y)| Cell::new(x as u32, y as u32))
                .collect();
            if cells.len() == len as usize {
                out.push(cells);
            }
        }
    }
    out
}

/// The total weight of falsified instances of the paper's rules for the
/// assumed map `a` over the fused map `y` (SEMANTICS §3–4), straight from the definitions.
pub fn falsified_weight(y: &CategoricalMap, a: &CategoricalMap, p: &OfficeParams) -> u64 {
    let mut cost = 0;
    for c in y.positions() {
        let fused = *y.get(c);
        if fused.is_fixed() {
            continue;
        }
        let assumed = *a.get(c);
        // default
        if assumed != fused {
            cost += p.w_default;
        }
        // empty
        let nb = neighbours(y, c);
        let k = nb.len() as u64;
        let fused_empty = nb.iter().filter(|n| *y.get(**n) == State::Empty).count() as u64;
        if fused_empty >= ceil_div(3 * k, 8) {
            let assumed_empty = nb.iter().filter(|n| *a.get(**n) == State::Empty).count() as u64;
            if !(assumed_empty >= ceil_div(6 * k, 8) && assumed == State::Empty) {
                cost += p.w_empty;
            }
        }
        // wall
        let need = ceil_div(p.wall_ratio.0 * (p.wall_len as u64 - 1), p.wall_ratio.1);
        let eligible: Vec<Vec<Cell>> = windows(y, c, p.wall_len)
            .into_iter()
            .filter(|w| w.iter().filter(|n| **n != c && *y.get(**n) == State::Occupied).count() as u64 >= need)
            .collect();
        if !eligible.is_empty() && !eligible.iter().any(|w| w.iter().all(|n| *a.get(*n) == State::Occupied)) {
            cost += p.w_wall;
        }
        // unexplored
        if fused == State::Unknown && nb.iter().all(|n| *y.get(*n) == State::Unknown) && assumed != State::Unknown {
            cost += p.w_unexplored;
        }
    }
    cost
}

/// The least falsified weight over every assignment of the uncertain cells
/// that adds no conflict, by enumeration.
pub fn brute_force_optimum(y: &CategoricalMap, p: &OfficeParams) -> u64 {
    let uncertain: Vec<Cell> = y.positions().filter(|c| y.get(*c).is_uncertain()).collect();
    let choices: Vec<Vec<State>> = uncertain
        .iter()
        .map(|c| {
            if *y.get(*c) == State::Unknown {
                vec![State::Empty, State::Occupied, State::Unknown]
            } else {
                State::ALL.to_vec()
            }
        })
        .collect();
    let mut a = y.clone();
    let mut idx = vec![0usize; uncertain.len()];
    let mut best = u64::MAX;
    loop {
        for (i, c) in uncertain.iter().enumerate() {
            *a.get_mut(*c) = choices[i][idx[i]];
        }
        best = best.min(falsified_weight(y, &a, p));
        // next assignment (odometer)
        let mut i = 0;
        loop {
            if i == idx.len() {
                return best;
            }
            idx[i] += 1;
            if idx[i] < choices[i].len() {
                break;
            }
            idx[i] = 0;
            i += 1;
        }
    }
}

fn is(view: View, at: Pos, s: State) -> Expr {
    Expr::Is { view, at, states: StateSet::single(s), span: Span::default() }
}

fn var(name: &str, kind: VarKind) -> VarInfo {
    VarInfo { name: name.to_owned(), kind, span: Span::default() }
}

/// The IR that `rules/office.rules` should check to, built by hand.
pub fn office_program(p: &OfficeParams) -> Program {
    let s = Span::default();
    let pct = |num, den| Bound::Fraction(Ratio::new(num, den).expect("ratio"));
    let rules = vec![
        Rule {
            name: "default".into(),
            span: s,
            weight: RuleWeight::Soft(p.w_default),
            priority: 0,
            scope: StateSet::UNCERTAIN,
            binder: None,
            each: None,
            guard: Expr::Bool(true),
            body: Expr::IsFused { at: Pos::Here, of: Pos::Here, span: s },
            vars: vec![],
        },
        Rule {
            name: "empty".into(),
            span: s,
            weight: RuleWeight::Soft(p.w_empty),
            priority: 0,
            scope: StateSet::UNCERTAIN,
            binder: None,
            each: None,
            guard: Expr::Count {
                var: VarId(0),
                over: Pattern::Moore(1),
                cond: Box::new(is(View::Fused, Pos::Var(VarId(0)), State::Empty)),
                cmp: Cmp::Ge,
                bound: pct(3, 8),
                span: s,
            },
            body: Expr::And(vec![
                Expr::Count {
                    var: VarId(1),
                    over: Pattern::Moore(1),
                    cond: Box::new(is(View::Assumed, Pos::Var(VarId(1)), State::Empty)),
                    cmp: Cmp::Ge,
                    bound: pct(3, 4),
                    span: s,
                },
                is(View::Assumed, Pos::Here, State::Empty),
            ]),
            vars: vec![var("n", VarKind::Cell), var("n", VarKind::Cell)],
        },
        Rule {
            name: "wall".into(),
            span: s,
            weight: RuleWeight::Soft(p.w_wall),
            priority: 0,
            scope: StateSet::UNCERTAIN,
            binder: Some(Binder {
                var: VarId(0),
                family: Family::Lines { len: p.wall_len, longest: p.wall_len, dirs: Direction::ALL.to_vec() },
                span: s,
            }),
            each: None,
            guard: Expr::Count {
                var: VarId(1),
                over: Pattern::Except(Box::new(Pattern::Window(VarId(0))), Box::new(Pattern::Here)),
                cond: Box::new(is(View::Fused, Pos::Var(VarId(1)), State::Occupied)),
                cmp: Cmp::Ge,
                bound: pct(p.wall_ratio.0, p.wall_ratio.1),
                span: s,
            },
            body: Expr::All {
                var: VarId(2),
                over: Pattern::Window(VarId(0)),
                cond: Box::new(is(View::Assumed, Pos::Var(VarId(2)), State::Occupied)),
                span: s,
            },
            vars: vec![var("w", VarKind::Window), var("n", VarKind::Cell), var("n", VarKind::Cell)],
        },
        Rule {
            name: "unexplored".into(),
            span: s,
            weight: RuleWeight::Soft(p.w_unexplored),
            priority: 0,
            scope: StateSet::UNCERTAIN,
            binder: None,
            each: None,
            guard: Expr::And(vec![
                is(View::Fused, Pos::Here, State::Unknown),
                Expr::All {
                    var: VarId(0),
                    over: Pattern::Moore(1),
                    cond: Box::new(is(View::Fused, Pos::Var(VarId(0)), State::Unknown)),
                    span: s,
                },
            ]),
            body: is(View::Assumed, Pos::Here, State::Unknown),
            vars: vec![var("n", VarKind::Cell)],
        },
    ];
    Program { params: vec![], stencils: vec![], rules, revisions: vec![] }
}
