//! Rule instances evaluated directly on a fused and an assumed map, with the
//! reasons in the rule's own terms ("7 of 8 neighbours assumed empty (needs ≥ 6)").
//!
//! This evaluator reads the IR without formulas or CNF, so it also serves as
//! an independent check of grounding and lowering.

use crate::check::ir::{Bound, Cmp, Expr, Family, Pattern, Pos, Program, Rule, VarId, View};
use crate::ground::eval::compare;
use crate::ground::patterns::{family_windows, pattern_cells, Env, Window};
use crate::map::{CategoricalMap, Cell};

pub struct Reasoner<'a> {
    pub program: &'a Program,
    pub fused: &'a CategoricalMap,
    pub assumed: &'a CategoricalMap,
}

/// An instance of a rule at a cell, judged on the assumed map.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Judgement {
    pub satisfied: bool,
    /// Why the guard holds (fused map).
    pub guard: Vec<String>,
    /// Why the body holds or fails (assumed map).
    pub body: Vec<String>,
}

impl Reasoner<'_> {
    /// `None` when the rule has no instance at `c`.
    pub fn judge(&self, rule: &Rule, c: Cell) -> Option<Judgement> {
        if !rule.scope.contains(*self.fused.get(c)) {
            return None;
        }
        let mut env = Env::new(c, rule.vars.len());
        match &rule.binder {
            None => {
                let mut guard = Vec::new();
                if !self.eval(rule, &mut env, &rule.guard, &mut guard) {
                    return None;
                }
                let mut body = Vec::new();
                let satisfied = self.eval(rule, &mut env, &rule.body, &mut body);
                Some(Judgement { satisfied, guard, body })
            }
            Some(b) => {
                let slot = b.var.0 as usize;
                let mut eligible = Vec::new();
                for w in family_windows(self.program, self.fused, c, &b.family) {
                    env.windows[slot] = Some(w);
                    let mut notes = Vec::new();
                    if self.eval(rule, &mut env, &rule.guard, &mut notes) {
                        let mut body = Vec::new();
                        let holds = self.eval(rule, &mut env, &rule.body, &mut body);
                        eligible.push((w, notes, holds, body));
                    }
                }
                if eligible.is_empty() {
                    return None;
                }
                let name = &rule.vars[slot].name;
                let guard = vec![format!(
                    "{} of the windows `{name}` in {} qualify",
                    eligible.len(),
                    family_text(self.program, &b.family)
                )];
                let (w, notes, holds, body) = eligible.iter().find(|e| e.2).unwrap_or(&eligible[0]);
                let mut lines: Vec<String> =
                    notes.iter().map(|n| format!("`{name}` = {}: {n}", window_text(w))).collect();
                if *holds {
                    lines.extend(body.iter().map(|b| format!("holds on {}: {b}", window_text(w))));
                } else {
                    lines.push(format!("no qualifying window holds; for instance {}:", window_text(w)));
                    lines.extend(body.iter().cloned());
                }
                Some(Judgement { satisfied: *holds, guard: guard.into_iter().chain(lines).collect(), body: vec![] })
            }
        }
    }

    fn pos(&self, env: &Env, p: Pos) -> Cell {
        match p {
            Pos::Here => env.here,
            Pos::Var(v) => env.cell(v),
        }
    }

    fn view(&self, v: View) -> &CategoricalMap {
        match v {
            View::Fused => self.fused,
            View::Assumed => self.assumed,
        }
    }

    fn eval(&self, rule: &Rule, env: &mut Env, e: &Expr, notes: &mut Vec<String>) -> bool {
        match e {
            Expr::Bool(b) => *b,
            Expr::Not(inner) => !self.eval(rule, env, inner, &mut Vec::new()),
            Expr::And(es) => {
                let mut all = true;
                for e in es {
                    all &= self.eval(rule, env, e, notes);
                }
                all
            }
            Expr::Or(es) => {
                let mut any = false;
                for e in es {
                    any |= self.eval(rule, env, e, notes);
                }
                any
            }
            Expr::Is { view, at, states, .. } => {
                let c = self.pos(env, *at);
                let s = *self.view(*view).get(c);
                let holds = states.contains(s);
                if *at == Pos::Here {
                    notes.push(format!("the cell is {} {s} (needs {states})", view_text(*view)));
                }
                holds
            }
            Expr::IsFused { at, of, .. } => {
                let (a, f) = (*self.assumed.get(self.pos(env, *at)), *self.fused.get(self.pos(env, *of)));
                if *at == Pos::Here {
                    notes.push(format!("the cell is assumed {a} (fused {f})"));
                }
                a == f
            }
            Expr::Count { var, over, cond, cmp, bound, .. } => {
                let (hits, k) = self.count(rule, env, *var, over, cond);
                let holds = compare(hits, *cmp, *bound, k);
                notes.push(format!(
                    "{hits} of {k} {} {} (needs {})",
                    pattern_text(self.program, rule, over),
                    cond_text(cond, *var),
                    needs_text(*cmp, *bound, k)
                ));
                holds
            }
            Expr::All { var, over, cond, .. } => {
                let (hits, k) = self.count(rule, env, *var, over, cond);
                notes.push(format!(
                    "{hits} of {k} {} {} (needs all)",
                    pattern_text(self.program, rule, over),
                    cond_text(cond, *var)
                ));
                hits == k
            }
            Expr::Any { var, over, cond, .. } => {
                let (hits, k) = self.count(rule, env, *var, over, cond);
                notes.push(format!(
                    "{hits} of {k} {} {} (needs one)",
                    pattern_text(self.program, rule, over),
                    cond_text(cond, *var)
                ));
                hits > 0
            }
            Expr::Some { var, over, cond, .. } => {
                let slot = var.0 as usize;
                let saved = env.windows[slot].take();
                let mut found = None;
                let windows = family_windows(self.program, self.fused, env.here, over);
                for w in &windows {
                    env.windows[slot] = Some(*w);
                    if self.eval(rule, env, cond, &mut Vec::new()) {
                        found = Some(*w);
                        break;
                    }
                }
                env.windows[slot] = saved;
                match found {
                    Some(w) => notes.push(format!("{} holds", window_text(&w))),
                    None => notes.push(format!(
                        "none of {} windows in {} holds",
                        windows.len(),
                        family_text(self.program, over)
                    )),
                }
                found.is_some()
            }
        }
    }

    fn count(&self, rule: &Rule, env: &mut Env, var: VarId, over: &Pattern, cond: &Expr) -> (u64, u64) {
        let cells = pattern_cells(self.program, self.fused, env, over);
        let slot = var.0 as usize;
        let saved = env.cells[slot];
        let mut hits = 0;
        for c in &cells {
            env.cells[slot] = Some(*c);
            hits += self.eval(rule, env, cond, &mut Vec::new()) as u64;
        }
        env.cells[slot] = saved;
        (hits, cells.len() as u64)
    }
}

fn view_text(v: View) -> &'static str {
    match v {
        View::Fused => "fused",
        View::Assumed => "assumed",
    }
}

fn pattern_text(program: &Program, rule: &Rule, p: &Pattern) -> String {
    match p {
        Pattern::Here => "of the cell itself".into(),
        Pattern::Moore(1) => "neighbours".into(),
        Pattern::Moore(r) => format!("cells within {r} (Moore)"),
        Pattern::VonNeumann(r) => format!("cells within {r} steps (von Neumann)"),
        Pattern::Rect { w, h, .. } => format!("cells of the {w}×{h} rectangle"),
        Pattern::Window(v) => format!("cells of `{}`", rule.vars[v.0 as usize].name),
        Pattern::Group(v, g) => {
            format!("cells of `{}.{}`", rule.vars[v.0 as usize].name, group_name(program, rule, *v, *g))
        }
        Pattern::Except(a, b) if **b == Pattern::Here => format!("{} besides the cell", pattern_text(program, rule, a)),
        Pattern::Except(a, b) => {
            format!("{} outside {}", pattern_text(program, rule, a), pattern_text(program, rule, b))
        }
    }
}

/// The drawing character of group `g` of the stencil that window variable `v` is placed from.
fn group_name(program: &Program, rule: &Rule, v: VarId, g: crate::check::ir::GroupId) -> String {
    let stencil = match &rule.binder {
        Some(b) if b.var == v => match &b.family {
            Family::Placements { stencil, .. } => Some(*stencil),
            _ => None,
        },
        _ => None,
    };
    stencil
        .and_then(|s| program.stencils[s.0 as usize].groups.get(g.0 as usize))
        .map_or_else(|| format!("group {}", g.0), |grp| grp.name.to_string())
}

fn cond_text(cond: &Expr, var: VarId) -> String {
    match cond {
        Expr::Is { view, at: Pos::Var(v), states, .. } if *v == var => format!("{} {states}", view_text(*view)),
        _ => "meeting the condition".into(),
    }
}

/// What the count needs, as a whole number of cells: a fraction bound is
/// resolved exactly (`≥ 70%` of 4 cells needs ≥ 3).
fn needs_text(cmp: Cmp, bound: Bound, k: u64) -> String {
    let (floor, ceil) = match bound {
        Bound::Count(b) => (b, b),
        Bound::Fraction(r) => (r.floor_of(k), r.ceil_of(k)),
    };
    let need = match cmp {
        Cmp::Ge => format!("≥ {ceil}"),
        Cmp::Gt => format!("≥ {}", floor + 1),
        Cmp::Le => format!("≤ {floor}"),
        Cmp::Lt if ceil == 0 => "< 0".to_owned(),
        Cmp::Lt => format!("≤ {}", ceil - 1),
        Cmp::Eq if floor == ceil => format!("= {floor}"),
        Cmp::Eq => "a fraction no count can equal".to_owned(),
        Cmp::Ne if floor == ceil => format!("≠ {floor}"),
        Cmp::Ne => "any count".to_owned(),
    };
    match bound {
        Bound::Count(_) => need,
        Bound::Fraction(r) => format!("{need}, {}% of {k}", fraction_percent(r)),
    }
}

fn fraction_percent(r: crate::check::ir::Ratio) -> String {
    let p = r.num as f64 * 100.0 / r.den as f64;
    if (p - p.round()).abs() < 1e-9 {
        format!("{}", p.round())
    } else {
        format!("{p}")
    }
}

fn family_text(program: &Program, f: &Family) -> String {
    match f {
        Family::Lines { len, dirs } => {
            let names: Vec<&str> = dirs.iter().map(|d| d.name()).collect();
            format!("lines of {len} ({})", names.join(", "))
        }
        Family::Rects { w, h } => format!("{w}×{h} rectangles"),
        Family::Placements { stencil, .. } => format!("placements of `{}`", program.stencils[stencil.0 as usize].name),
    }
}

/// "the horizontal window (2,1)–(6,1)".
pub fn window_text(w: &Window) -> String {
    match *w {
        Window::Line { x, y, sx, sy, len } => {
            let dir = match (sx, sy) {
                (1, 0) => "horizontal",
                (0, 1) => "vertical",
                (1, 1) => "diagonal",
                _ => "antidiagonal",
            };
            let n = len as i64 - 1;
            format!("the {dir} window ({x},{y})–({},{})", x + n * sx, y + n * sy)
        }
        Window::Rect { x, y, w, h } => format!("the rectangle ({x},{y})–({},{})", x + w as i64 - 1, y + h as i64 - 1),
        Window::Placement { x, y, .. } => format!("the placement at ({x},{y})"),
    }
}
