//! Explaining a derived map: which rule instances touch a cell and why they
//! hold or fail, what forcing another state would cost, and which rule
//! decided each changed cell.

pub mod reasons;
pub mod strength;
pub mod text;

use crate::derive::Run;
use crate::ground::cells::CellVars;
use crate::ir::{Expr, Family, IntExpr, Pattern, Pos, Program};
use crate::map::{CategoricalMap, Cell, State};
use crate::solve::{components, sat, solve_component, Deadline};
use reasons::Reasoner;
use rustsat::types::{Lit, Var};

/// The full explanation of one cell ([`explain_cell`]): its states, the instances that read it, and counterfactuals.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CellReport {
    /// The cell as `(x, y)`, (0, 0) being the bottom-left cell.
    pub cell: (u32, u32),
    /// Its state in the fused map Y.
    pub fused: State,
    /// Its state in the derived map.
    pub derived: State,
    /// The instances that read this cell, nearest first (Chebyshev distance), then by rule order.
    pub instances: Vec<InstanceReport>,
    /// The cost of forcing each other state; empty for a fixed cell or when the optimum is not proven.
    pub counterfactuals: Vec<Counterfactual>,
    /// A fixed cell that a `revise` declaration makes a variable.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub revised: bool,
    /// For a changed cell: what going back would cost, and the masses a derived `.npy` gives it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub derived_masses: Option<DerivedMasses>,
}

/// A changed cell's masses in a derived mass map ([`strength::derived_mass`]).
#[derive(Clone, Debug, serde::Serialize)]
pub struct DerivedMasses {
    /// The weight the derived map loses if this cell alone goes back to its fused state.
    pub keep_cost: strength::KeepCost,
    /// The mass scale K used.
    pub scale: u64,
    /// m(∅), m(e), m(o), m(Θ).
    pub masses: [f64; 4],
}

/// One rule instance that reads the explained cell, judged on the derived map.
#[derive(Clone, Debug, serde::Serialize)]
pub struct InstanceReport {
    /// The rule's name.
    pub rule: String,
    /// The cell `(x, y)` the instance is placed at, which may differ from the explained cell.
    pub at: (u32, u32),
    /// `None` for a hard rule.
    pub weight: Option<u64>,
    /// The rule's priority level (`@ LEVEL`); left out of JSON when 0.
    #[serde(skip_serializing_if = "crate::derive::is_zero")]
    pub priority: i64,
    /// Whether its body holds on the derived map.
    pub satisfied: bool,
    /// Why, in the rule's own terms: the guard's reasons (fused map), then the body's (assumed map).
    pub reasons: Vec<String>,
}

/// What it would cost to force the cell into another state.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Counterfactual {
    /// The state the cell is forced into (never its derived state).
    pub state: State,
    /// Extra falsified weight over the optimum (scaled by priority levels); `None` when the state is not allowed.
    pub extra_cost: Option<u64>,
    /// With priority levels: the change of each level's own falsified weight, highest first, as
    /// `(level, change)`; a lower level may gain (negative) what a higher one loses. Empty with one level.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub per_level: Vec<(i64, i64)>,
}

/// Which rule decided a changed cell.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Decision {
    /// The changed cell as `(x, y)`, (0, 0) being the bottom-left cell.
    pub cell: (u32, u32),
    /// Its state in the fused map Y.
    pub fused: State,
    /// Its state in the derived map (different from `fused`).
    pub derived: State,
    /// The heaviest satisfied rule instance that would fail if the cell kept
    /// its fused state; `None` when no single instance needs the change.
    pub rule: Option<String>,
}

/// How far (in cells, Chebyshev) an instance can look from its cell.
pub fn reach(program: &Program) -> u32 {
    fn shift(p: Pos) -> u32 {
        let (_, dx, dy) = p.split();
        dx.unsigned_abs().max(dy.unsigned_abs())
    }
    fn pattern(p: &Pattern) -> u32 {
        match p {
            // A region's cells and border are within its rule's `max` of the anchor, added per rule.
            Pattern::Here | Pattern::Window(_) | Pattern::Group(..) | Pattern::Region(_) | Pattern::Border(_) => 0,
            Pattern::Around(p, at) => pattern(p) + shift(*at),
            Pattern::Moore(r) | Pattern::VonNeumann(r) => *r,
            Pattern::Rect { w, h, dx, dy } => {
                let xs = dx.unsigned_abs().max((dx + *w as i32 - 1).unsigned_abs());
                let ys = dy.unsigned_abs().max((dy + *h as i32 - 1).unsigned_abs());
                xs.max(ys)
            }
            Pattern::Except(a, _) => pattern(a),
        }
    }
    fn family(program: &Program, f: &Family) -> u32 {
        match f {
            Family::Lines { longest, .. } => longest.saturating_sub(1),
            Family::Rects { w, h, .. } => w.max(h).saturating_sub(1),
            Family::Placements { stencil, .. } => {
                let s = &program.stencils[stencil.0 as usize];
                s.width.max(s.height).saturating_sub(1)
            }
        }
    }
    fn int(program: &Program, e: &IntExpr) -> u32 {
        match e {
            IntExpr::Const(_) | IntExpr::Size(_) => 0,
            IntExpr::Mass { at, .. } => shift(*at),
            IntExpr::Count { over, cond, .. } => pattern(over) + expr(program, cond),
            IntExpr::Neg(inner) => int(program, inner),
            IntExpr::Binary { lhs, rhs, .. } => int(program, lhs).max(int(program, rhs)),
        }
    }
    fn expr(program: &Program, e: &Expr) -> u32 {
        match e {
            Expr::Bool(_) => 0,
            Expr::Is { at, .. } => shift(*at),
            Expr::Mass { at, bound, .. } => match bound {
                crate::ir::MassBound::Mass(q, _) => shift(*at).max(shift(*q)),
                crate::ir::MassBound::Ratio(_) => shift(*at),
            },
            Expr::IsFused { at, of, .. } => shift(*at).max(shift(*of)),
            Expr::Compare { lhs, rhs, .. } => int(program, lhs).max(int(program, rhs)),
            Expr::Not(e) => expr(program, e),
            Expr::And(es) | Expr::Or(es) => es.iter().map(|e| expr(program, e)).max().unwrap_or(0),
            Expr::Count { over, cond, .. } | Expr::All { over, cond, .. } | Expr::Any { over, cond, .. } => {
                pattern(over) + expr(program, cond)
            }
            Expr::Some { over, cond, .. } => family(program, over) + expr(program, cond),
        }
    }
    program
        .rules
        .iter()
        .map(|r| {
            r.binder.as_ref().map_or(0, |b| family(program, &b.family))
                + r.each.as_ref().map_or(0, |e| e.regions.max)
                + expr(program, &r.guard).max(expr(program, &r.body))
        })
        .max()
        .unwrap_or(0)
}

fn cell_vars(run: &Run, fused: &CategoricalMap, c: Cell) -> Option<(Var, Var)> {
    let d = run.grounding.cells.dense_index(fused, c)?;
    Some((CellVars::empty_var(d), CellVars::occupied_var(d)))
}

/// The full explanation of one cell.
/// `mass_scale` is the K of the derived masses (see [`strength`]).
pub fn explain_cell(program: &Program, fused: &CategoricalMap, run: &Run, c: Cell, mass_scale: u64) -> CellReport {
    let derived = &run.derivation.derived;
    let reasoner = Reasoner { program, fused, assumed: derived, evidence: run.evidence.as_deref() };
    let r = reach(program) as i64;
    let vars = cell_vars(run, fused, c);
    let mut touching: Vec<(i64, usize)> = Vec::new();
    for (i, inst) in run.grounding.instances.iter().enumerate() {
        let (dx, dy) = (inst.cell.x as i64 - c.x as i64, inst.cell.y as i64 - c.y as i64);
        if dx.abs().max(dy.abs()) > r {
            continue;
        }
        let reads_cell = inst.cell == c
            || vars.is_some_and(|(e, o)| {
                run.grounding.formulas.support(inst.body).iter().any(|l| l.var() == e || l.var() == o)
            });
        if reads_cell {
            touching.push((dx.abs().max(dy.abs()), i));
        }
    }
    touching.sort_by_key(|(d, i)| (*d, run.grounding.instances[*i].rule, *i));
    // Every instance whose body reads the cell is among them.
    let read_by: Vec<usize> = touching.iter().map(|(_, i)| *i).collect();
    let instances = touching
        .into_iter()
        .filter_map(|(_, i)| {
            let inst = &run.grounding.instances[i];
            let rule = &program.rules[inst.rule as usize];
            let j = reasoner.judge(rule, inst.cell)?;
            Some(InstanceReport {
                rule: rule.name.clone(),
                at: (inst.cell.x, inst.cell.y),
                weight: run.grounding.weight(program, i),
                priority: rule.priority,
                satisfied: j.satisfied,
                reasons: j.guard.into_iter().chain(j.body).collect(),
            })
        })
        .collect();
    CellReport {
        cell: (c.x, c.y),
        fused: *fused.get(c),
        derived: *derived.get(c),
        instances,
        counterfactuals: counterfactuals(run, fused, c),
        revised: fused.get(c).is_fixed() && vars.is_some(),
        derived_masses: strength::keep_cost(program, fused, run, c, read_by.iter().copied()).map(|keep_cost| {
            DerivedMasses {
                keep_cost,
                scale: mass_scale,
                masses: strength::derived_mass(*derived.get(c), keep_cost, mass_scale).0,
            }
        }),
    }
}

/// Re-solves the cell's component with the cell forced into each other state.
pub fn counterfactuals(run: &Run, fused: &CategoricalMap, c: Cell) -> Vec<Counterfactual> {
    let Some((e, o)) = cell_vars(run, fused, c) else { return Vec::new() };
    let cnf = &run.cnf;
    // The cell's E and O may lie in different components (a ∅ cell has no
    // `E ∨ O` clause) or in none: a link clause joins them for the split and
    // is taken out again, so the component holds every clause either reaches.
    let link = [e.pos_lit(), o.pos_lit()];
    let hard: Vec<&[Lit]> = cnf.hard.iter().map(|c| &c[..]).chain(std::iter::once(&link[..])).collect();
    let parts = components::partition(cnf.n_vars, &hard, &cnf.soft);
    let Some(k) = parts.component_of(e.idx32()) else { return Vec::new() };
    let mut comp = parts.component(k, &hard, &cnf.soft);
    // The link clause came last, so it is the component's last hard clause.
    comp.hard.pop();
    let local = |v: Var| comp.vars.binary_search(&v.idx32()).ok().map(|i| Var::new(i as u32));
    let deadline = Deadline::NONE;
    let Ok(base) = solve_component(&comp, &cnf.levels, &deadline, sat::Backend::default()) else { return Vec::new() };
    if base.lower_bound != base.cost {
        return Vec::new();
    }
    let current = *run.derivation.derived.get(c);
    State::ALL
        .into_iter()
        .filter(|s| *s != current)
        .map(|s| {
            let allowed = !(s == State::Conflict && *fused.get(c) == State::Unknown);
            let extra_cost = allowed
                .then(|| {
                    let mut forced = comp.clone();
                    let m = s.mask();
                    for (v, bit) in [(e, m & 1 == 1), (o, m & 2 == 2)] {
                        let l = local(v)?;
                        forced.hard.push(vec![if bit { l.pos_lit() } else { l.neg_lit() }]);
                    }
                    let out = solve_component(&forced, &cnf.levels, &deadline, sat::Backend::default()).ok()?;
                    // Only a proven optimum gives a true difference.
                    (out.lower_bound == out.cost).then_some(())?;
                    Some(out.cost)
                })
                .flatten();
            let per_level = match extra_cost {
                Some(forced) if cnf.levels.len() > 1 => {
                    let (now, then) = (cnf.levels.split(base.cost), cnf.levels.split(forced));
                    let change = now.iter().zip(then).map(|(a, b)| i64::try_from(b).unwrap_or(i64::MAX) - *a as i64);
                    cnf.levels.iter().map(|l| l.priority).zip(change).collect()
                }
                _ => Vec::new(),
            };
            Counterfactual {
                state: s,
                extra_cost: extra_cost.map(|forced| forced.saturating_sub(base.cost)),
                per_level,
            }
        })
        .collect()
}

/// For every cell the rules changed, the rule that decided it.
pub fn decisions(program: &Program, fused: &CategoricalMap, run: &Run) -> Vec<Decision> {
    let derived = &run.derivation.derived;
    let g = &run.grounding;
    let model = &run.model;
    let value = |l: Lit| model[l.var().idx()] != l.is_neg();
    // Per changed cell: (weight, rule index) of the heaviest instance that needs the change.
    let mut best: Vec<Option<(u64, u32)>> = vec![None; fused.len()];
    for (i, inst) in g.instances.iter().enumerate() {
        let Some(w) = g.weight(program, i) else { continue };
        if !g.formulas.eval(inst.body, &value) {
            continue;
        }
        for d in strength::cells_read(g, inst.body) {
            let cell = g.cells.uncertain()[d as usize];
            let keep = *fused.get(cell);
            if *derived.get(cell) == keep {
                continue;
            }
            if !strength::holds_with(g, model, inst.body, d, keep) {
                let slot = &mut best[fused.index(cell)];
                if slot.is_none_or(|(bw, br)| w > bw || (w == bw && inst.rule < br)) {
                    *slot = Some((w, inst.rule));
                }
            }
        }
    }
    fused
        .positions()
        .filter(|c| derived.get(*c) != fused.get(*c))
        .map(|c| Decision {
            cell: (c.x, c.y),
            fused: *fused.get(c),
            derived: *derived.get(c),
            rule: best[fused.index(c)].map(|(_, r)| program.rules[r as usize].name.clone()),
        })
        .collect()
}
