//! Rule instances evaluated directly on a fused and an assumed map, with the
//! reasons in the rule's own terms ("7 of 8 neighbours assumed empty (needs ≥ 6)").
//!
//! This evaluator reads the IR without formulas or CNF, so it also serves as
//! an independent check of grounding and lowering.

use crate::ground::eval::{apply, compare, holds, mass_test, size_of};
use crate::ground::patterns::{family_windows, pattern_cells, pattern_cells_unordered, Env, Window};
use crate::ground::regions;
use crate::ir::{Bound, Cmp, Expr, Family, IntExpr, MassBound, Pattern, Pos, Program, Rule, VarId, View};
use crate::map::evidence::{units_at, units_or_vacuous, Evidence, MassOf, UNITS};
use crate::map::{CategoricalMap, Cell};

/// Judges rule instances straight from the checked program on a fused map Y and an assumed map a.
pub struct Reasoner<'a> {
    /// The checked program whose rules are judged.
    pub program: &'a Program,
    /// The fused map Y, read by scopes, guards and `fused(...)`.
    pub fused: &'a CategoricalMap,
    /// The assumed map a, read by `cell(...)` in bodies; same size as `fused`.
    pub assumed: &'a CategoricalMap,
    /// The fused masses read by `mass(...)`, if the map came with any (else all of a cell's mass is on its state).
    pub evidence: Option<&'a Evidence>,
}

/// An instance of a rule at a cell, judged on the assumed map.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Judgement {
    /// Whether the instance's body holds on the assumed map (for some eligible window, with a family).
    pub satisfied: bool,
    /// Why the guard holds (fused map).
    pub guard: Vec<String>,
    /// Why the body holds or fails (assumed map).
    pub body: Vec<String>,
}

/// Why a rule did or did not hold at a cell ([`Reasoner::why_not`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "verdict", content = "reasons", rename_all = "snake_case")]
pub enum WhyNot {
    /// The cell's fused state is outside the rule's `at` states.
    OutOfScope(String),
    /// A `for each` rule: no region of at most its size is anchored at the cell.
    NoRegion(String),
    /// The instance's scaled weight is below 1.
    Dropped(String),
    /// The guard fails (for every window of a family): its reasons on the fused map.
    Guard(Vec<String>),
    /// The rule has an instance here, judged on the assumed map.
    Judged(Judgement),
}

/// Fixed cells a failed count lists, at most.
const MAX_CELLS_SHOWN: usize = 8;

/// Whether a condition reads the assumed map (else fixed cells are no different from others).
fn reads_assumed(e: &Expr) -> bool {
    match e {
        Expr::Is { view, .. } => *view == View::Assumed,
        Expr::IsFused { .. } => true,
        Expr::Not(inner) => reads_assumed(inner),
        Expr::And(es) | Expr::Or(es) => es.iter().any(reads_assumed),
        _ => false,
    }
}

/// Windows whose failed guard `why_not` lists, at most.
const MAX_WINDOWS_SHOWN: usize = 40;

/// Why no region of a `for each` rule is anchored at `c`.
fn region_miss(fused: &CategoricalMap, r: &crate::ir::Regions, c: Cell) -> String {
    let s = *fused.get(c);
    if !r.states.contains(s) {
        return format!("the cell is fused {s}, not one of the regions' states {}", r.states);
    }
    let found = regions::find(fused, r);
    let at = found.regions.iter().find(|g| g.cells.contains(&c));
    match at {
        Some(g) => format!("the cell belongs to the region anchored at {} (its first cell in row order)", g.cells[0]),
        None => format!("the cell's component has more than {} cells (max {})", r.max, r.max),
    }
}

/// Reasons being collected, or not: the certificate check after every solve
/// judges every instance and has no use for the text.
pub struct Notes(Option<Vec<String>>);

impl Notes {
    fn on() -> Notes {
        Notes(Some(Vec::new()))
    }

    fn off() -> Notes {
        Notes(None)
    }

    fn push(&mut self, note: impl FnOnce() -> String) {
        if let Some(v) = &mut self.0 {
            Self::record(v, note);
        }
    }

    /// Out of line, so that the formatting stays out of the evaluator's hot loop.
    #[cold]
    #[inline(never)]
    fn record(notes: &mut Vec<String>, note: impl FnOnce() -> String) {
        notes.push(note());
    }

    fn take(self) -> Vec<String> {
        self.0.unwrap_or_default()
    }
}

impl Reasoner<'_> {
    /// Whether the rule's instance at `c` holds on the assumed map (`None`: no
    /// instance there), without reasons: a window settles the instance once it
    /// both qualifies and holds; the guard of a window whose body fails matters
    /// only until one window qualifies.
    pub fn holds(&self, rule: &Rule, c: Cell) -> Option<bool> {
        self.holds_weighted(rule, c).map(|(holds, _)| holds)
    }

    /// [`Self::holds`] with the instance's weight (0 for a hard rule).
    pub fn holds_weighted(&self, rule: &Rule, c: Cell) -> Option<(bool, u64)> {
        let (mut env, weight) = self.instance(rule, c)?;
        self.holds_in(rule, &mut env).map(|holds| (holds, weight))
    }

    /// The environment and weight of `rule`'s instance at `c`: `None` outside
    /// the rule's scope, at a cell that is no region's anchor for a `for each`
    /// rule, or when a scaled weight is below 1.
    fn instance(&self, rule: &Rule, c: Cell) -> Option<(Env, u64)> {
        if !rule.scope.contains(*self.fused.get(c)) {
            return None;
        }
        let mut env = Env::new(c, rule.vars.len());
        if let Some(each) = &rule.each {
            env.region = Some(std::sync::Arc::new(regions::at(self.fused, &each.regions, c)?));
        }
        let weight = rule.weight.of_instance(|e| self.int(rule, &mut env, e))?;
        Some((env, weight))
    }

    fn holds_in(&self, rule: &Rule, env: &mut Env) -> Option<bool> {
        let c = env.here;
        let Some(b) = &rule.binder else {
            return self.truth(rule, env, &rule.guard).then(|| self.truth(rule, env, &rule.body));
        };
        let slot = b.var.0 as usize;
        let mut instance = false;
        for w in family_windows(self.program, self.fused, c, &b.family) {
            env.windows[slot] = Some(w);
            let body = self.truth(rule, env, &rule.body);
            if (body || !instance) && self.truth(rule, env, &rule.guard) {
                if body {
                    return Some(true);
                }
                instance = true;
            }
        }
        instance.then_some(false)
    }

    /// Why the rule does or does not hold at `c`, in the order an instance is
    /// made: the scope, the region (for `for each`), the weight, the guard of
    /// each window, then the body (on the assumed map).
    pub fn why_not(&self, rule: &Rule, c: Cell) -> WhyNot {
        let fused = *self.fused.get(c);
        if !rule.scope.contains(fused) {
            return WhyNot::OutOfScope(format!(
                "the cell is fused {fused}; the rule applies at {} cells",
                crate::check::print::scope_name(rule.scope)
            ));
        }
        if let Some(each) = &rule.each {
            if regions::at(self.fused, &each.regions, c).is_none() {
                return WhyNot::NoRegion(region_miss(self.fused, &each.regions, c));
            }
        }
        let Some((mut env, _)) = self.instance(rule, c) else {
            return WhyNot::Dropped("the weight computed for this instance is below 1: it is dropped".into());
        };
        match &rule.binder {
            None => {
                let mut guard = Notes::on();
                if !self.eval(rule, &mut env, &rule.guard, &mut guard) {
                    return WhyNot::Guard(guard.take());
                }
                self.judge(rule, c).map_or(WhyNot::Guard(Vec::new()), WhyNot::Judged)
            }
            Some(b) => {
                let slot = b.var.0 as usize;
                let windows = family_windows(self.program, self.fused, c, &b.family);
                if windows.is_empty() {
                    return WhyNot::Guard(vec![format!(
                        "no window of {} through the cell fits in the map",
                        family_text(self.program, &b.family)
                    )]);
                }
                let mut failed = Vec::new();
                for w in &windows {
                    env.windows[slot] = Some(*w);
                    let mut notes = Notes::on();
                    if self.eval(rule, &mut env, &rule.guard, &mut notes) {
                        return self.judge(rule, c).map_or(WhyNot::Guard(Vec::new()), WhyNot::Judged);
                    }
                    failed.push(format!("{}: {}", window_text(w), notes.take().join("; ")));
                }
                let name = &rule.vars[slot].name;
                let mut lines = vec![format!(
                    "none of the {} windows `{name}` in {} qualifies:",
                    windows.len(),
                    family_text(self.program, &b.family)
                )];
                lines.extend(failed.into_iter().take(MAX_WINDOWS_SHOWN));
                if windows.len() > MAX_WINDOWS_SHOWN {
                    lines.push(format!("... and {} more", windows.len() - MAX_WINDOWS_SHOWN));
                }
                WhyNot::Guard(lines)
            }
        }
    }

    /// `None` when the rule has no instance at `c`.
    pub fn judge(&self, rule: &Rule, c: Cell) -> Option<Judgement> {
        let (mut env, _) = self.instance(rule, c)?;
        match &rule.binder {
            None => {
                let mut guard = Notes::on();
                if !self.eval(rule, &mut env, &rule.guard, &mut guard) {
                    return None;
                }
                let mut body = Notes::on();
                let satisfied = self.eval(rule, &mut env, &rule.body, &mut body);
                Some(Judgement { satisfied, guard: guard.take(), body: body.take() })
            }
            Some(b) => {
                let slot = b.var.0 as usize;
                let mut eligible = Vec::new();
                for w in family_windows(self.program, self.fused, c, &b.family) {
                    env.windows[slot] = Some(w);
                    let mut guard_notes = Notes::on();
                    if self.eval(rule, &mut env, &rule.guard, &mut guard_notes) {
                        let mut body = Notes::on();
                        let holds = self.eval(rule, &mut env, &rule.body, &mut body);
                        eligible.push((w, guard_notes.take(), holds, body.take()));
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

    /// The cell at a position, `None` off the grid (where no state holds).
    fn pos(&self, env: &Env, p: Pos) -> Option<Cell> {
        env.at(self.fused, p)
    }

    /// The value of integer arithmetic, counts judged on their views.
    fn int(&self, rule: &Rule, env: &mut Env, e: &IntExpr) -> i128 {
        match e {
            IntExpr::Const(c) => i128::from(*c),
            IntExpr::Size(v) => size_of(self.program, self.fused, env, *v),
            IntExpr::Mass { at, of } => {
                i128::from(units_or_vacuous(self.evidence, self.fused, self.pos(env, *at), *of))
            }
            IntExpr::Count { var, over, cond } => i128::from(self.count(rule, env, *var, over, cond).0),
            IntExpr::Neg(inner) => -self.int(rule, env, inner),
            IntExpr::Binary { op, lhs, rhs } => {
                let (a, b) = (self.int(rule, env, lhs), self.int(rule, env, rhs));
                apply(*op, a, b)
            }
        }
    }

    fn view(&self, v: View) -> &CategoricalMap {
        match v {
            View::Fused => self.fused,
            View::Assumed => self.assumed,
        }
    }

    /// The truth of `e` without reasons: the same semantics as [`Self::eval`],
    /// kept small and stopping each count once it is settled, for judging every
    /// instance of a map.
    fn truth(&self, rule: &Rule, env: &mut Env, e: &Expr) -> bool {
        match e {
            Expr::Bool(b) => *b,
            Expr::Not(inner) => !self.truth(rule, env, inner),
            Expr::And(es) => es.iter().all(|e| self.truth(rule, env, e)),
            Expr::Or(es) => es.iter().any(|e| self.truth(rule, env, e)),
            Expr::Is { view, at, states, .. } => {
                self.pos(env, *at).is_some_and(|c| states.contains(*self.view(*view).get(c)))
            }
            Expr::IsFused { at, of, .. } => match (self.pos(env, *at), self.pos(env, *of)) {
                (Some(a), Some(o)) => self.assumed.get(a) == self.fused.get(o),
                _ => false,
            },
            Expr::Mass { at, of, cmp, bound, .. } => self
                .pos(env, *at)
                .is_some_and(|c| mass_test(self.evidence, self.fused, (c, *of), *cmp, *bound, |q| self.pos(env, q))),
            Expr::Compare { lhs, cmp, rhs, .. } => {
                let (a, b) = (self.int(rule, env, lhs), self.int(rule, env, rhs));
                holds(a - b, *cmp)
            }
            Expr::Count { var, over, cond, cmp, bound, .. } => {
                self.decide(rule, env, (*var, over, cond), CountTest::Compare(*cmp, *bound))
            }
            Expr::All { var, over, cond, .. } => self.decide(rule, env, (*var, over, cond), CountTest::All),
            Expr::Any { var, over, cond, .. } => self.decide(rule, env, (*var, over, cond), CountTest::Any),
            Expr::Some { .. } => self.eval(rule, env, e, &mut Notes::off()),
        }
    }

    fn eval(&self, rule: &Rule, env: &mut Env, e: &Expr, notes: &mut Notes) -> bool {
        match e {
            Expr::Bool(b) => *b,
            Expr::Not(inner) => !self.eval(rule, env, inner, &mut Notes::off()),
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
                let Some(c) = self.pos(env, *at) else { return false };
                let s = *self.view(*view).get(c);
                let holds = states.contains(s);
                if *at == Pos::Here {
                    notes.push(|| format!("the cell is {} {s} (needs {states})", view_text(*view)));
                }
                holds
            }
            Expr::Mass { at, of, cmp, bound, .. } => {
                let Some(c) = self.pos(env, *at) else { return false };
                let holds = mass_test(self.evidence, self.fused, (c, *of), *cmp, *bound, |q| self.pos(env, q));
                let value =
                    |c: Cell, of: MassOf| f64::from(units_at(self.evidence, self.fused, c, of)) / f64::from(UNITS);
                let rhs = match *bound {
                    MassBound::Ratio(r) => r.to_string(),
                    MassBound::Mass(q, other) => match self.pos(env, q) {
                        Some(d) => format!("{}({d}, {}) = {}", other.name(), other.state(), value(d, other)),
                        None => format!("{}(off the grid)", other.name()),
                    },
                };
                notes.push(|| {
                    let verdict = if holds { "holds" } else { "fails" };
                    format!("{}({c}, {}) = {} {cmp} {rhs} {verdict}", of.name(), of.state(), value(c, *of))
                });
                holds
            }
            Expr::IsFused { at, of, .. } => {
                let (Some(at_cell), Some(of_cell)) = (self.pos(env, *at), self.pos(env, *of)) else { return false };
                let (a, f) = (*self.assumed.get(at_cell), *self.fused.get(of_cell));
                if *at == Pos::Here {
                    notes.push(|| format!("the cell is assumed {a} (fused {f})"));
                }
                a == f
            }
            Expr::Compare { lhs, cmp, rhs, .. } => {
                let (a, b) = (self.int(rule, env, lhs), self.int(rule, env, rhs));
                let holds = holds(a - b, *cmp);
                notes.push(|| {
                    // How far the left side is from the nearest value that holds.
                    let off = match cmp {
                        _ if holds => None,
                        Cmp::Ge => Some((b - a, "short")),
                        Cmp::Gt => Some((b - a + 1, "short")),
                        Cmp::Le => Some((a - b, "too many")),
                        Cmp::Lt => Some((a - b + 1, "too many")),
                        Cmp::Eq | Cmp::Ne => None,
                    };
                    match off {
                        Some((n, what)) => format!("{a} {cmp} {b} fails: {n} {what}"),
                        None => format!("{a} {cmp} {b} {}", if holds { "holds" } else { "fails" }),
                    }
                });
                holds
            }
            Expr::Count { .. } | Expr::All { .. } | Expr::Any { .. } if notes.0.is_none() => self.truth(rule, env, e),
            Expr::Count { var, over, cond, cmp, bound, .. } => {
                let (hits, k) = self.count(rule, env, *var, over, cond);
                let holds = compare(hits, *cmp, *bound, k);
                notes.push(|| {
                    format!(
                        "{hits} of {k} {} {} (needs {}){}",
                        pattern_text(self.program, rule, over),
                        cond_text(cond, *var),
                        needs_text(*cmp, *bound, k),
                        if holds { String::new() } else { shortfall(*cmp, *bound, k, hits) }
                    ) + &if holds {
                        String::new()
                    } else {
                        // Too few: the fixed cells that fail the condition are against it; too many: those that pass.
                        let want = !matches!(cmp, Cmp::Le | Cmp::Lt);
                        self.fixed_against(rule, env, (*var, over, cond), want)
                    }
                });
                holds
            }
            Expr::All { var, over, cond, .. } => {
                let (hits, k) = self.count(rule, env, *var, over, cond);
                notes.push(|| {
                    format!(
                        "{hits} of {k} {} {} (needs all){}",
                        pattern_text(self.program, rule, over),
                        cond_text(cond, *var),
                        if hits == k { String::new() } else { format!(": {} short", k - hits) }
                    ) + &if hits == k { String::new() } else { self.fixed_against(rule, env, (*var, over, cond), true) }
                });
                hits == k
            }
            Expr::Any { var, over, cond, .. } => {
                let (hits, k) = self.count(rule, env, *var, over, cond);
                notes.push(|| {
                    format!(
                        "{hits} of {k} {} {} (needs one)",
                        pattern_text(self.program, rule, over),
                        cond_text(cond, *var)
                    )
                });
                hits > 0
            }
            Expr::Some { var, over, cond, .. } => {
                let slot = var.0 as usize;
                let saved = env.windows[slot].take();
                let mut found = None;
                let windows = family_windows(self.program, self.fused, env.here, over);
                for w in &windows {
                    env.windows[slot] = Some(*w);
                    if self.eval(rule, env, cond, &mut Notes::off()) {
                        found = Some(*w);
                        break;
                    }
                }
                env.windows[slot] = saved;
                match found {
                    Some(w) => notes.push(|| format!("{} holds", window_text(&w))),
                    None => notes.push(|| {
                        format!("none of {} windows in {} holds", windows.len(), family_text(self.program, over))
                    }),
                }
                found.is_some()
            }
        }
    }

    /// `test` on the number of cells `var` of `over` meeting `cond`, stopping
    /// as soon as the remaining cells cannot change the answer.
    fn decide(&self, rule: &Rule, env: &mut Env, counted: Counted<'_>, test: CountTest) -> bool {
        if let Some(result) = self.decide_on_line(rule, env, counted, test) {
            return result;
        }
        let (var, over, cond) = counted;
        // One list per nesting depth, reused: judging every instance of a map
        // would otherwise allocate once per window and pattern.
        thread_local!(static SCRATCH: std::cell::RefCell<Vec<Vec<Cell>>> = const { std::cell::RefCell::new(Vec::new()) });
        let mut cells = SCRATCH.with(|s| s.borrow_mut().pop()).unwrap_or_default();
        pattern_cells_unordered(self.program, self.fused, env, over, &mut cells);
        let k = cells.len() as u64;
        let turn = Turn::of(test, k);
        let slot = var.0 as usize;
        let saved = env.cells[slot];
        let mut hits = 0;
        let mut result = None;
        for (i, c) in cells.iter().enumerate() {
            if let Some(settled) = turn.settled(hits, k - i as u64) {
                result = Some(settled);
                break;
            }
            env.cells[slot] = Some(*c);
            hits += self.truth(rule, env, cond) as u64;
        }
        env.cells[slot] = saved;
        SCRATCH.with(|s| s.borrow_mut().push(cells));
        result.unwrap_or_else(|| test.holds(hits, k))
    }

    /// [`Self::decide`] over a line window (`w` or `w except here`), walking the
    /// line in place: the common case of wall-like rules, judged at every cell.
    fn decide_on_line(&self, rule: &Rule, env: &mut Env, counted: Counted<'_>, test: CountTest) -> Option<bool> {
        let (var, over, cond) = counted;
        let (window, skip_here) = match over {
            Pattern::Window(v) => (env.windows[v.0 as usize]?, false),
            Pattern::Except(a, b) if **b == Pattern::Here => match **a {
                Pattern::Window(v) => (env.windows[v.0 as usize]?, true),
                _ => return None,
            },
            _ => return None,
        };
        let Window::Line { x, y, sx, sy, len } = window else { return None };
        let here = env.here;
        let at = |i: i64| Cell::new((x + i * sx) as u32, (y + i * sy) as u32);
        // Where `here` lies on the line, if it does: solved from the coordinate that moves.
        let (hx, hy) = (here.x as i64, here.y as i64);
        let step_of = |from: i64, to: i64, step: i64| if step == 0 { None } else { Some((to - from) / step) };
        let index = step_of(x, hx, sx).or_else(|| step_of(y, hy, sy));
        let contains_here =
            skip_here && index.is_some_and(|i| (0..len as i64).contains(&i) && x + i * sx == hx && y + i * sy == hy);
        let k = len as u64 - contains_here as u64;
        let slot = var.0 as usize;
        let saved = env.cells[slot];
        let direct = match cond {
            Expr::Is { view, at: Pos::Var(v), states, .. } if *v == var => Some((self.view(*view), *states)),
            _ => None,
        };
        let turn = Turn::of(test, k);
        let (mut hits, mut seen) = (0u64, 0u64);
        let mut result = None;
        for i in 0..len as i64 {
            let c = at(i);
            if contains_here && c == here {
                continue;
            }
            if let Some(settled) = turn.settled(hits, k - seen) {
                result = Some(settled);
                break;
            }
            hits += match direct {
                // `view(n) is STATES` on the bound cell: read the map straight away.
                Some((map, states)) => states.contains(*map.get(c)),
                None => {
                    env.cells[slot] = Some(c);
                    self.truth(rule, env, cond)
                }
            } as u64;
            seen += 1;
        }
        env.cells[slot] = saved;
        Some(result.unwrap_or_else(|| test.holds(hits, k)))
    }

    /// The cells of a count's pattern that are fixed in the fused map and whose
    /// condition on the assumed map is not `want` (so no assumption can change
    /// them), as `; fixed against it: (3,4) occupied, ...`; empty when the
    /// condition does not read the assumed map or no such cell exists.
    fn fixed_against(&self, rule: &Rule, env: &mut Env, (var, over, cond): Counted<'_>, want: bool) -> String {
        if !reads_assumed(cond) {
            return String::new();
        }
        let slot = var.0 as usize;
        let saved = env.cells[slot];
        let mut against = Vec::new();
        // Revised cells (`revise occupied`) are variables, not fixed.
        let variable = self.program.variable_states();
        for c in pattern_cells(self.program, self.fused, env, over) {
            env.cells[slot] = Some(c);
            let fused = *self.fused.get(c);
            if !variable.contains(fused) && self.truth(rule, env, cond) != want {
                against.push(format!("{c} {fused}"));
            }
        }
        env.cells[slot] = saved;
        match against.len() {
            0 => String::new(),
            n if n > MAX_CELLS_SHOWN => {
                format!("; fixed against it: {}, ... ({n} cells)", against[..MAX_CELLS_SHOWN].join(", "))
            }
            _ => format!("; fixed against it: {}", against.join(", ")),
        }
    }

    fn count(&self, rule: &Rule, env: &mut Env, var: VarId, over: &Pattern, cond: &Expr) -> (u64, u64) {
        let cells = pattern_cells(self.program, self.fused, env, over);
        let slot = var.0 as usize;
        let saved = env.cells[slot];
        let mut hits = 0;
        for c in &cells {
            env.cells[slot] = Some(*c);
            hits += self.eval(rule, env, cond, &mut Notes::off()) as u64;
        }
        env.cells[slot] = saved;
        (hits, cells.len() as u64)
    }
}

/// What is counted: the cell variable, the pattern it ranges over, the condition.
type Counted<'e> = (VarId, &'e Pattern, &'e Expr);

/// The test a count is put to.
#[derive(Clone, Copy)]
enum CountTest {
    Compare(Cmp, Bound),
    All,
    Any,
}

impl CountTest {
    fn holds(self, hits: u64, k: u64) -> bool {
        match self {
            CountTest::Compare(cmp, bound) => compare(hits, cmp, bound, k),
            CountTest::All => hits == k,
            CountTest::Any => hits > 0,
        }
    }

    /// True when the answer changes at most once as the count grows.
    fn monotone(self) -> bool {
        match self {
            CountTest::Compare(cmp, _) => matches!(cmp, Cmp::Ge | Cmp::Gt | Cmp::Le | Cmp::Lt),
            CountTest::All | CountTest::Any => true,
        }
    }
}

/// Where a count test over `k` cells changes its answer, found once per
/// pattern so that each counted cell costs two integer comparisons.
enum Turn {
    /// Not known to change at most once: count to the end.
    Unknown,
    /// The same answer for every count.
    Constant(bool),
    /// True exactly from `hits ≥ .0` on.
    From(u64),
    /// True exactly below `hits < .0`.
    Below(u64),
}

impl Turn {
    fn of(test: CountTest, k: u64) -> Turn {
        if !test.monotone() {
            return Turn::Unknown;
        }
        let (first, last) = (test.holds(0, k), test.holds(k, k));
        if first == last {
            return Turn::Constant(first);
        }
        // The least count whose answer is `last`, by bisection.
        let (mut lo, mut hi) = (0, k);
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if test.holds(mid, k) == last {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        if last {
            Turn::From(hi)
        } else {
            Turn::Below(hi)
        }
    }

    /// The answer, if `hits` so far and `remaining` cells to count settle it.
    fn settled(&self, hits: u64, remaining: u64) -> Option<bool> {
        match *self {
            Turn::Unknown => None,
            Turn::Constant(answer) => Some(answer),
            Turn::From(t) if hits >= t => Some(true),
            Turn::From(t) if hits + remaining < t => Some(false),
            Turn::Below(t) if hits >= t => Some(false),
            Turn::Below(t) if hits + remaining < t => Some(true),
            _ => None,
        }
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
        Pattern::Around(p, _) => format!("{} around a cell", pattern_text(program, rule, p)),
        Pattern::Region(v) => format!("cells of region `{}`", rule.vars[v.0 as usize].name),
        Pattern::Border(v) => format!("cells around region `{}`", rule.vars[v.0 as usize].name),
        Pattern::Except(a, b) if **b == Pattern::Here => format!("{} besides the cell", pattern_text(program, rule, a)),
        Pattern::Except(a, b) => {
            format!("{} outside {}", pattern_text(program, rule, a), pattern_text(program, rule, b))
        }
    }
}

/// The drawing character of group `g` of the stencil that window variable `v` is placed from.
fn group_name(program: &Program, rule: &Rule, v: VarId, g: crate::ir::GroupId) -> String {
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

/// By how much a failed count missed: `: 2 short` (too few) or `: 1 too many`.
fn shortfall(cmp: Cmp, bound: Bound, k: u64, hits: u64) -> String {
    let (floor, ceil) = match bound {
        Bound::Count(b) => (b, b),
        Bound::Fraction(r) => (r.floor_of(k), r.ceil_of(k)),
    };
    let (least, most) = match cmp {
        Cmp::Ge => (ceil, u64::MAX),
        Cmp::Gt => (floor + 1, u64::MAX),
        Cmp::Le => (0, floor),
        Cmp::Lt => (0, ceil.saturating_sub(1)),
        Cmp::Eq | Cmp::Ne => return String::new(),
    };
    if hits < least {
        format!(": {} short", least - hits)
    } else if hits > most {
        format!(": {} too many", hits - most)
    } else {
        String::new()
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

fn fraction_percent(r: crate::ir::Ratio) -> String {
    let p = r.num as f64 * 100.0 / r.den as f64;
    if (p - p.round()).abs() < 1e-9 {
        format!("{}", p.round())
    } else {
        format!("{p}")
    }
}

fn family_text(program: &Program, f: &Family) -> String {
    match f {
        Family::Lines { len, longest, dirs } => {
            let names: Vec<&str> = dirs.iter().map(|d| d.name()).collect();
            let lengths = if longest > len { format!("{len} to {longest}") } else { len.to_string() };
            format!("lines of {lengths} ({})", names.join(", "))
        }
        Family::Rects { w, h, rotations: false } => format!("{w}×{h} rectangles"),
        Family::Rects { w, h, rotations: true } => format!("{w}×{h} and {h}×{w} rectangles"),
        Family::Placements { stencil, turns, .. } => {
            let name = &program.stencils[stencil.0 as usize].name;
            match turns.len() {
                1 => format!("placements of `{name}`"),
                n => format!("placements of `{name}` in {n} orientations"),
            }
        }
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
