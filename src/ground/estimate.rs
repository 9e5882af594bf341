//! An upper bound on the size of grounding, lowering and solving a program
//! over a map, computed before any formula is built, so that a job that
//! cannot fit in memory fails in a second with the figures instead of after
//! an hour.
//!
//! Guards are decided as grounding decides them (they read only the fused
//! map, and line counts take constant time), so the instances and the
//! windows are counted exactly. Each accepted body is then bounded as a tree
//! without sharing, with every cell of every pattern taken as uncertain.
//! Literals are shared by all instances, so they are bounded once per
//! uncertain cell. The real grounding also shares sub-formulas and folds
//! fixed cells to constants, so it usually needs less. Conditions on the
//! fused map cost nothing: grounding decides them too.

use super::cells::CellVars;
use super::eval::Evaluator;
use super::formula::FormulaSizes;
use super::line_counts::table_bytes;
use super::patterns::{family_windows as windows_at, Env};
use crate::ir::{Cmp, Connectivity, Expr, Family, IntExpr, Pattern, Program, Rule, VarId, View};
use crate::map::{CategoricalMap, State};
use rayon::prelude::*;

/// Upper bounds on the sizes of one job. Saturating: a bound never wraps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct SizeEstimate {
    /// Rule instances: exact from [`estimate`]; every cell in a rule's scope from [`quick_estimate`].
    pub instances: u64,
    /// Formula nodes.
    pub nodes: u64,
    /// Hard clauses of the CNF (Tseitin definitions and cardinality encodings).
    pub clauses: u64,
    /// Literals over all those clauses.
    pub literals: u64,
    /// Bytes of memory: formulas, CNF and the solver's copy with its watches.
    pub bytes: u64,
}

/// Memory per formula node: the node and its index-set entry (hash, index),
/// its definition slot in lowering and one auxiliary variable.
const NODE_BYTES: u64 = 112;
/// Memory per clause: rustsat's clause vector, CaDiCaL's clause header and two watches.
const CLAUSE_BYTES: u64 = 96;
/// Memory per literal: once in rustsat's CNF, once in CaDiCaL's, once in a node's children.
const LITERAL_BYTES: u64 = 12;
/// Memory per instance: the instance, its body literal and its soft clause.
const INSTANCE_BYTES: u64 = 48;
/// Memory per map cell: the grid, the derived copy and the dense cell index.
const CELL_BYTES: u64 = 8;
/// Per uncertain cell, the shared nodes of its literals (E, O, their
/// negations) and of the state sets over them ("is unknown" is E ∧ O, ...).
const CELL_NODES: Cost = Cost { nodes: 8, clauses: 8, literals: 16 };

/// A coarser upper bound than [`estimate`] that decides no guard: every cell
/// in a rule's scope is an instance and every window is accepted. It takes
/// one pass over the cells' states, so checking it first costs nothing.
pub fn quick_estimate(program: &Program, map: &CategoricalMap) -> SizeEstimate {
    let mut per_state = [0u64; 4];
    for s in map.cells() {
        per_state[s.mask() as usize] += 1;
    }
    let uncertain = per_state[State::Unknown.mask() as usize] + per_state[State::Conflict.mask() as usize];
    let mut instances = 0u64;
    let mut total = CELL_NODES.times(uncertain).plus(Cost { nodes: 0, clauses: uncertain, literals: 2 * uncertain });
    for rule in &program.rules {
        let n: u64 =
            State::ALL.into_iter().filter(|s| rule.scope.contains(*s)).map(|s| per_state[s.mask() as usize]).sum();
        instances = instances.saturating_add(n);
        let body = body_cost(program, rule, largest_region(rule));
        let cost = match &rule.binder {
            None => body,
            Some(b) => Cost::connective(body, family_windows(program, &b.family)),
        };
        if uncertain > 0 {
            total = total.plus(cost.unwrap_or(Cost::ZERO).plus(Cost { nodes: 0, clauses: 1, literals: 1 }).times(n));
        }
    }
    finish(total, instances, map, line_tables_bound(program, map))
}

/// The upper bound for `program` over `map`, in time linear in the cells
/// (times the windows per cell of each rule).
pub fn estimate(program: &Program, map: &CategoricalMap) -> SizeEstimate {
    estimate_within(program, map, u64::MAX).0
}

/// Bytes as `1.5 GiB`, `20.0 MiB`, `512 B` (binary units, one decimal).
pub fn human_bytes(bytes: u64) -> String {
    bytesize::ByteSize(bytes).display().iec().to_string()
}

/// The bytes any job over `map` needs whatever its rules: the map, its
/// derived copy, the index of its uncertain cells and their "no new
/// conflicts" clauses. A lower bound, so a job above the limit by this alone
/// is refused before anything is built.
pub fn map_bytes(map: &CategoricalMap) -> u64 {
    let uncertain = map.cells().iter().filter(|s| s.is_uncertain()).count() as u64;
    finish(Cost { nodes: 0, clauses: uncertain, literals: 2 * uncertain }, 0, map, 0).bytes
}

/// Rows estimated in parallel between two checks against the limit.
const ROWS_PER_STEP: u32 = 64;

/// [`estimate`], stopped as soon as it passes `limit` bytes: then the
/// estimate so far (already above the limit) and `false`; otherwise the whole
/// estimate and `true`. Refusing a job far over the limit takes a fraction of
/// the full count, since the rows are summed in order.
pub fn estimate_within(program: &Program, map: &CategoricalMap, limit: u64) -> (SizeEstimate, bool) {
    let variable = program.variable_states();
    let uncertain = map.cells().iter().filter(|s| variable.contains(**s)).count() as u64;
    let mut instances = 0u64;
    let mut total = CELL_NODES.times(uncertain);
    // The "no new conflicts" clauses, two literals each.
    total = total.plus(Cost { nodes: 0, clauses: uncertain, literals: 2 * uncertain });
    // The cells alone may be over the limit: then refuse before building the
    // evaluator's tables, which for a huge map take gigabytes themselves.
    let cells_only = finish(total, 0, map, 0);
    if cells_only.bytes > limit {
        return (cells_only, false);
    }
    let vars = CellVars::new(map, variable);
    let eval = Evaluator::new(program, map, &vars);
    let bodies: Vec<Option<Cost>> = program.rules.iter().map(|r| body_cost(program, r, largest_region(r))).collect();
    // Region rules: one instance per region, its body bounded with the region's own sizes.
    for rule in &program.rules {
        let Some(each) = &rule.each else { continue };
        for region in super::regions::find(map, &each.regions).regions {
            let sizes = (region.cells.len() as u64, region.border.len() as u64);
            let mut env = Env::new(region.anchor(), rule.vars.len());
            env.region = Some(region);
            if !eval.decide(&mut env, &rule.guard) {
                continue;
            }
            instances = instances.saturating_add(1);
            if uncertain > 0 {
                let body = body_cost(program, rule, sizes).unwrap_or(Cost::ZERO);
                total = total.plus(body).plus(Cost { nodes: 0, clauses: 1, literals: 1 });
            }
        }
    }
    let row = |y: u32| -> (Cost, u64) {
        let mut total = Cost::ZERO;
        let mut instances = 0u64;
        for x in 0..map.width() {
            let c = crate::map::Cell::new(x, y);
            for (rule, body) in program.rules.iter().zip(&bodies) {
                if !rule.scope.contains(*map.get(c)) || rule.each.is_some() {
                    continue;
                }
                let mut env = Env::new(c, rule.vars.len());
                let accepted = match &rule.binder {
                    None => u64::from(eval.decide(&mut env, &rule.guard)),
                    Some(b) => {
                        let mut n = 0;
                        for w in windows_at(program, map, c, &b.family) {
                            env.windows[b.var.0 as usize] = Some(w);
                            n += u64::from(eval.decide(&mut env, &rule.guard));
                        }
                        n
                    }
                };
                if accepted == 0 {
                    continue;
                }
                instances += 1;
                if uncertain == 0 {
                    continue;
                }
                let cost = match (&rule.binder, body) {
                    (_, None) => None,
                    (None, Some(b)) => Some(*b),
                    (Some(_), Some(b)) => Cost::connective(Some(*b), accepted),
                };
                // A soft instance's unit clause.
                total = total.plus(cost.unwrap_or(Cost::ZERO)).plus(Cost { nodes: 0, clauses: 1, literals: 1 });
            }
        }
        (total, instances)
    };
    let mut y0 = 0;
    while y0 < map.height() {
        let y1 = y0.saturating_add(ROWS_PER_STEP).min(map.height());
        let (cost, n) = (y0..y1)
            .into_par_iter()
            .map(row)
            .reduce(|| (Cost::ZERO, 0), |(a, m), (b, n)| (a.plus(b), m.saturating_add(n)));
        total = total.plus(cost);
        instances = instances.saturating_add(n);
        // The line-count tables the guards built are the ones grounding builds too.
        let so_far = finish(total, instances, map, eval.lines.bytes());
        if so_far.bytes > limit {
            return (so_far, y1 == map.height());
        }
        y0 = y1;
    }
    (finish(total, instances, map, eval.lines.bytes()), true)
}

/// The bytes of the whole job (formulas, CNF, solver, map) projected from what
/// a grounding has really built so far: shared and folded nodes counted once,
/// each `And`/`Or` child one Tseitin clause of two literals plus one long
/// clause per node, each counter cell two clauses of three literals. Unlike
/// [`estimate`] this is not a bound but the expected size, so grounding can
/// account for memory as it goes.
pub fn projected_bytes(sizes: FormulaSizes, instances: u64, map: &CategoricalMap, tables: u64) -> u64 {
    let cost = Cost {
        nodes: sizes.nodes,
        clauses: sizes.nodes.saturating_add(sizes.edges).saturating_add(sizes.counter_cells.saturating_mul(2)),
        literals: sizes.edges.saturating_mul(3).saturating_add(sizes.counter_cells.saturating_mul(6)),
    };
    finish(cost, instances, map, tables).bytes
}

/// An upper bound on the bytes of the line-count tables grounding may build:
/// one per direction and state set that a `count` over a line window tests
/// on the fused map.
fn line_tables_bound(program: &Program, map: &CategoricalMap) -> u64 {
    fn visit(e: &Expr, sets: &mut Vec<u8>) {
        match e {
            Expr::Count { cond, .. } => {
                if let Expr::Is { view: View::Fused, states, .. } = &**cond {
                    if !sets.contains(&states.bits()) {
                        sets.push(states.bits());
                    }
                }
                visit(cond, sets);
            }
            Expr::All { cond, .. } | Expr::Any { cond, .. } | Expr::Some { cond, .. } => visit(cond, sets),
            Expr::Compare { lhs, rhs, .. } => {
                visit_int(lhs, sets);
                visit_int(rhs, sets);
            }
            Expr::Not(inner) => visit(inner, sets),
            Expr::And(es) | Expr::Or(es) => es.iter().for_each(|e| visit(e, sets)),
            Expr::Bool(_) | Expr::Is { .. } | Expr::IsFused { .. } | Expr::Mass { .. } => {}
        }
    }
    fn visit_int(e: &IntExpr, sets: &mut Vec<u8>) {
        match e {
            IntExpr::Const(_) | IntExpr::Size(_) | IntExpr::Mass { .. } => {}
            IntExpr::Count { cond, .. } => {
                if let Expr::Is { view: View::Fused, states, .. } = &**cond {
                    if !sets.contains(&states.bits()) {
                        sets.push(states.bits());
                    }
                }
                visit(cond, sets);
            }
            IntExpr::Neg(inner) => visit_int(inner, sets),
            IntExpr::Binary { lhs, rhs, .. } => {
                visit_int(lhs, sets);
                visit_int(rhs, sets);
            }
        }
    }
    let mut sets = Vec::new();
    for rule in &program.rules {
        visit(&rule.guard, &mut sets);
        visit(&rule.body, &mut sets);
    }
    const DIRECTIONS: u64 = 4;
    (sets.len() as u64 * DIRECTIONS).saturating_mul(table_bytes(map))
}

/// The estimate with its bytes; `tables`: bytes of line-count tables.
fn finish(total: Cost, instances: u64, map: &CategoricalMap, tables: u64) -> SizeEstimate {
    let bytes = [
        (total.nodes, NODE_BYTES),
        (total.clauses, CLAUSE_BYTES),
        (total.literals, LITERAL_BYTES),
        (instances, INSTANCE_BYTES),
        (map.len() as u64, CELL_BYTES),
    ]
    .iter()
    .fold(tables, |sum, (n, b)| sum.saturating_add(n.saturating_mul(*b)));
    SizeEstimate { instances, nodes: total.nodes, clauses: total.clauses, literals: total.literals, bytes }
}

/// What one formula may cost beyond the shared literals. `None` is a
/// condition on the fused map only, which folds to a constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Cost {
    nodes: u64,
    clauses: u64,
    literals: u64,
}

impl Cost {
    const ZERO: Cost = Cost { nodes: 0, clauses: 0, literals: 0 };

    fn plus(self, o: Cost) -> Cost {
        Cost {
            nodes: self.nodes.saturating_add(o.nodes),
            clauses: self.clauses.saturating_add(o.clauses),
            literals: self.literals.saturating_add(o.literals),
        }
    }

    fn times(self, k: u64) -> Cost {
        Cost {
            nodes: self.nodes.saturating_mul(k),
            clauses: self.clauses.saturating_mul(k),
            literals: self.literals.saturating_mul(k),
        }
    }

    /// An `And` or `Or` over `n` children costing `child` each: one node, and
    /// at most n binary clauses (And) or one clause of n + 1 literals (Or).
    fn connective(child: Option<Cost>, n: u64) -> Option<Cost> {
        let child = child.filter(|_| n > 0)?;
        let own = Cost { nodes: 1, clauses: n.saturating_add(1), literals: n.saturating_mul(2).saturating_add(1) };
        Some(child.times(n).plus(own))
    }

    /// A count of `n` children against a threshold k ≤ n: the sequential
    /// counter has n·k registers and about 2·n·k clauses of up to three
    /// literals; `=` and `≠` need two thresholds.
    fn count(child: Option<Cost>, n: u64, thresholds: u64) -> Option<Cost> {
        let child = child.filter(|_| n > 0)?;
        let registers = n.saturating_mul(n).saturating_mul(thresholds);
        let own = Cost {
            nodes: registers.saturating_add(1),
            clauses: registers.saturating_mul(2).saturating_add(n),
            literals: registers.saturating_mul(6).saturating_add(n),
        };
        Some(child.times(n).plus(own))
    }
}

/// The families bound to the window variables in scope.
type Bound<'a> = Vec<(VarId, &'a Family)>;

/// The cells and border cells of the largest region a rule may have
/// (a region of n cells has at most 4n or 8n border cells).
fn largest_region(rule: &Rule) -> (u64, u64) {
    match &rule.each {
        None => (0, 0),
        Some(e) => {
            let n = u64::from(e.regions.max);
            let per_cell = if e.regions.connectivity == Connectivity::Moore { 8 } else { 4 };
            (n, n.saturating_mul(per_cell))
        }
    }
}

/// The cost of one window's (or the instance's) body; `region`: the cells
/// and border cells of the instance's region.
fn body_cost(program: &Program, rule: &Rule, region: (u64, u64)) -> Option<Cost> {
    let mut bound = Scope { windows: Vec::new(), region };
    if let Some(b) = &rule.binder {
        bound.windows.push((b.var, &b.family));
    }
    expr_cost(program, &mut bound, &rule.body)
}

/// What the variables in scope stand for, as far as sizes go.
struct Scope<'a> {
    windows: Bound<'a>,
    region: (u64, u64),
}

/// A linear comparison: the counts' cells, repeated by their multiples, in one counter.
fn int_cost<'a>(program: &'a Program, bound: &mut Scope<'a>, e: &'a IntExpr, scale: u64, out: &mut (u64, Cost)) {
    match e {
        IntExpr::Const(_) | IntExpr::Size(_) | IntExpr::Mass { .. } => {}
        IntExpr::Count { over, cond, .. } => {
            let n = pattern_cells(program, bound, over).saturating_mul(scale);
            out.0 = out.0.saturating_add(n);
            out.1 = out.1.plus(expr_cost(program, bound, cond).unwrap_or(Cost::ZERO).times(n));
        }
        IntExpr::Neg(inner) => int_cost(program, bound, inner, scale, out),
        IntExpr::Binary { op, lhs, rhs } => match (op, &**lhs, &**rhs) {
            (crate::ir::IntOp::Mul, IntExpr::Const(c), other) | (crate::ir::IntOp::Mul, other, IntExpr::Const(c)) => {
                int_cost(program, bound, other, scale.saturating_mul(c.unsigned_abs()), out)
            }
            _ => {
                int_cost(program, bound, lhs, scale, out);
                int_cost(program, bound, rhs, scale, out);
            }
        },
    }
}

fn expr_cost<'a>(program: &'a Program, bound: &mut Scope<'a>, e: &'a Expr) -> Option<Cost> {
    match e {
        Expr::Compare { lhs, cmp, rhs, .. } => {
            let mut counted = (0, Cost::ZERO);
            int_cost(program, bound, lhs, 1, &mut counted);
            int_cost(program, bound, rhs, 1, &mut counted);
            let thresholds = if matches!(cmp, Cmp::Eq | Cmp::Ne) { 2 } else { 1 };
            let (n, children) = counted;
            Cost::count(Some(Cost::ZERO), n, thresholds).map(|c| c.plus(children))
        }
        Expr::Bool(_) => None,
        // Negation is pushed to the literals: at worst a mirrored copy of the child.
        Expr::Not(a) => expr_cost(program, bound, a).map(|c| c.times(2)),
        Expr::And(xs) | Expr::Or(xs) => {
            let live: Vec<Cost> = xs.iter().filter_map(|x| expr_cost(program, bound, x)).collect();
            let n = live.len() as u64;
            let sum = live.into_iter().fold(Cost::ZERO, Cost::plus);
            (n > 0).then(|| sum.plus(Cost { nodes: 1, clauses: n + 1, literals: 2 * n + 1 }))
        }
        // A shared literal node (or state-set node), counted once per cell.
        Expr::Is { view: View::Assumed, .. } | Expr::IsFused { .. } => Some(Cost::ZERO),
        Expr::Is { view: View::Fused, .. } | Expr::Mass { .. } => None,
        Expr::Count { over, cond, cmp, .. } => {
            let n = pattern_cells(program, bound, over);
            let thresholds = if matches!(cmp, Cmp::Eq | Cmp::Ne) { 2 } else { 1 };
            Cost::count(expr_cost(program, bound, cond), n, thresholds)
        }
        Expr::All { over, cond, .. } | Expr::Any { over, cond, .. } => {
            let n = pattern_cells(program, bound, over);
            Cost::connective(expr_cost(program, bound, cond), n)
        }
        Expr::Some { var, over, cond, .. } => {
            bound.windows.push((*var, over));
            let child = expr_cost(program, bound, cond);
            bound.windows.pop();
            Cost::connective(child, family_windows(program, over))
        }
    }
}

/// At most how many cells a pattern has at one instance.
fn pattern_cells(program: &Program, bound: &Scope, p: &Pattern) -> u64 {
    let window_family = |v: &VarId| bound.windows.iter().rev().find(|(w, _)| w == v).map(|(_, f)| *f);
    match p {
        Pattern::Around(p, _) => pattern_cells(program, bound, p),
        Pattern::Region(_) => bound.region.0,
        Pattern::Border(_) => bound.region.1,
        Pattern::Here => 1,
        Pattern::Moore(r) => {
            let side = 2 * *r as u64 + 1;
            side * side - 1
        }
        Pattern::VonNeumann(r) => 2 * *r as u64 * (*r as u64 + 1),
        Pattern::Rect { w, h, .. } => *w as u64 * *h as u64,
        Pattern::Window(v) => window_family(v).map_or(0, |f| window_cells(program, f)),
        Pattern::Group(v, g) => match window_family(v) {
            Some(Family::Placements { stencil, .. }) => program
                .stencils
                .get(stencil.0 as usize)
                .and_then(|s| s.groups.get(g.0 as usize))
                .map_or(0, |g| g.cells.len() as u64),
            _ => 0,
        },
        Pattern::Except(a, _) => pattern_cells(program, bound, a),
    }
}

/// Cells in one window of a family.
fn window_cells(program: &Program, f: &Family) -> u64 {
    match f {
        Family::Lines { longest, .. } => *longest as u64,
        Family::Rects { w, h, .. } => *w as u64 * *h as u64,
        Family::Placements { stencil, .. } => {
            program.stencils.get(stencil.0 as usize).map_or(0, |s| s.groups.iter().map(|g| g.cells.len() as u64).sum())
        }
    }
}

/// At most how many windows of a family pass through one cell.
fn family_windows(program: &Program, f: &Family) -> u64 {
    match f {
        Family::Lines { len, longest, dirs } => (*len..=*longest).map(u64::from).sum::<u64>() * dirs.len() as u64,
        Family::Rects { w, h, rotations } => *w as u64 * *h as u64 * if *rotations { 2 } else { 1 },
        Family::Placements { stencil, on, turns, .. } => {
            let Some(s) = program.stencils.get(stencil.0 as usize) else { return 0 };
            let per_turn = match on {
                Some(g) => s.groups.get(g.0 as usize).map_or(0, |g| g.cells.len() as u64),
                None => s.groups.iter().map(|g| g.cells.len() as u64).sum(),
            };
            per_turn * turns.len() as u64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Grid, StateSet};

    #[test]
    fn sizes_read_in_binary_units_with_one_decimal() {
        assert_eq!(human_bytes(512), "512 B");
        assert_eq!(human_bytes(20 << 20), "20.0 MiB");
        assert_eq!(human_bytes(3 << 29), "1.5 GiB");
        assert_eq!(human_bytes(1536), "1.5 KiB");
    }

    fn program(source: &str) -> Program {
        crate::check::analyse(source, &[]).expect("valid program").program
    }

    #[test]
    fn fused_only_conditions_cost_nothing() {
        let p = program("rule r weight 1 { when fused(here) is unknown then fused(here) is unknown }");
        let map = Grid::filled(10, 10, State::Unknown);
        let e = estimate(&p, &map);
        assert_eq!(e.instances, 100);
        assert_eq!(e.nodes, 8 * 100, "a body on the fused map adds nothing to the cells' shared literals");
    }

    #[test]
    fn rejected_guards_give_no_instances() {
        let p = program(
            "rule wall weight 1 { for some w in lines(3) when count(n in w: fused(n) is occupied) >= 2 \
             then all(n in w: cell(n) is occupied) }",
        );
        let mut map = Grid::filled(5, 5, State::Empty);
        *map.get_mut(crate::map::Cell::new(2, 2)) = State::Unknown;
        assert_eq!(estimate(&p, &map).instances, 0, "no window has two occupied cells");
        *map.get_mut(crate::map::Cell::new(3, 2)) = State::Occupied;
        *map.get_mut(crate::map::Cell::new(4, 2)) = State::Occupied;
        let e = estimate(&p, &map);
        assert_eq!(e.instances, 1);
        // One accepted window: its And of 3 children, and the Or over that one window.
        assert_eq!(e.nodes, 8 + 1 + 1);
        // Without deciding the guard: three windows through the cell in each of four directions.
        let q = quick_estimate(&p, &map);
        assert_eq!((q.instances, q.nodes), (1, 8 + 12 + 1), "12 windows of one And each, one Or");
        assert!(q.bytes >= e.bytes);
    }

    #[test]
    fn fixed_map_has_no_formulas_and_bound_grows_with_the_pattern() {
        let small = program("rule r weight 1 { then count(n in moore(1): cell(n) is empty) >= 3 }");
        let big = program("rule r weight 1 { then count(n in moore(3): cell(n) is empty) >= 3 }");
        let fixed = Grid::filled(8, 8, State::Empty);
        assert_eq!(estimate(&small, &fixed).nodes, 0);
        let mut map = Grid::filled(8, 8, State::Empty);
        *map.get_mut(crate::map::Cell::new(3, 3)) = State::Unknown;
        let (s, b) = (estimate(&small, &map), estimate(&big, &map));
        assert_eq!(s.instances, 1);
        // The shared nodes of the one uncertain cell, 64 counter registers and the count node.
        assert_eq!(s.nodes, 8 + 64 + 1);
        assert!(b.nodes > s.nodes && b.clauses > s.clauses && b.bytes > s.bytes);
    }

    #[test]
    fn line_count_tables_are_counted() {
        let one = program(
            "rule wall weight 1 { for some w in lines(3) when count(n in w: fused(n) is occupied) >= 2 \
             then all(n in w: cell(n) is occupied) }",
        );
        let two = program(
            "rule wall weight 1 { for some w in lines(3) when count(n in w: fused(n) is occupied) >= 2 \
             and count(n in w: fused(n) is empty) <= 1 then all(n in w: cell(n) is occupied) }",
        );
        let mut map = Grid::filled(9, 7, State::Unknown);
        *map.get_mut(crate::map::Cell::new(4, 3)) = State::Occupied;
        let table = table_bytes(&map);
        assert_eq!(line_tables_bound(&one, &map), 4 * table);
        assert_eq!(line_tables_bound(&two, &map), 8 * table);
        // The fine estimate counts the tables its guards built: lines(3) runs in all four directions.
        let vars = CellVars::new(&map, StateSet::UNCERTAIN);
        let eval = Evaluator::new(&two, &map, &vars);
        let fine = estimate(&two, &map).bytes;
        let mut env = Env::new(crate::map::Cell::new(4, 3), two.rules[0].vars.len());
        let b = two.rules[0].binder.as_ref().expect("binder");
        for w in windows_at(&two, &map, crate::map::Cell::new(4, 3), &b.family) {
            env.windows[b.var.0 as usize] = Some(w);
            eval.decide(&mut env, &two.rules[0].guard);
        }
        // The first count is false everywhere (one occupied cell), so `and` never reads the second.
        assert_eq!(eval.lines.bytes(), 4 * table);
        assert!(fine >= 4 * table + map_bytes(&map), "the tables are in the estimate: {fine}");
        assert!(quick_estimate(&two, &map).bytes >= fine);
    }

    #[test]
    fn the_projection_of_a_grounding_is_below_the_upper_bound() {
        let p = program("rule r weight 1 { then count(n in moore(2): cell(n) is empty) >= 60% }");
        let mut map = Grid::filled(30, 20, State::Unknown);
        for (i, c) in map.cells_mut().iter_mut().enumerate() {
            *c = [State::Unknown, State::Empty, State::Occupied, State::Unknown, State::Conflict][i % 5];
        }
        let g = crate::ground::ground(&p, &map).expect("ground");
        let projected = projected_bytes(g.formulas.sizes(), g.instances.len() as u64, &map, 0);
        let bound = estimate(&p, &map).bytes;
        assert!(projected > map_bytes(&map) && projected <= bound, "{} < {projected} <= {bound}", map_bytes(&map));
    }
}
